// glTF -> Scene in two steps, as Filament's gltfio splits them: scene/gltf_reader.cpp reads and
// checks the file, scene/gltf_scene_builder.cpp builds the Scene (reading accessors through
// scene/gltf_accessors.cpp).
#include "scene/gltf_loader.h"

#include "core/files.h"
#include "scene/gltf_reader.h"
#include "scene/gltf_scene_builder.h"

namespace shadelab {
namespace fs = std::filesystem;

LoadedScene loadGltfFromMemory(std::span<const std::uint8_t> bytes, const std::string& file,
                               const fs::path& folder, const GltfLoadOptions& options) {
    return buildGltfScene(readGltfDocument(bytes, file, folder), file,
                          options); // read and check, then build
}

LoadedScene loadGltf(const fs::path& path, const GltfLoadOptions& options) {
    const std::string file = path.string();
    std::vector<std::uint8_t> bytes = readRegularFile(path, kMaxReadBytes, file);
    return buildGltfScene(readGltfDocument(std::move(bytes), file, path.parent_path()), file,
                          options);
}

} // namespace shadelab
