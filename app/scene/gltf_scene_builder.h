#pragma once
// The loader's second job (Filament's AssetLoader side): the Scene built from a glTF document
// that scene/gltf_reader.h read and checked. Textures, materials, meshes (their accessors read
// through scene/gltf_accessors.h), then the chosen scene's node graph: instances, cameras and
// lights, with the checks only building can make (node graph, transforms). Last, the images
// the drawn materials use are decoded, within the file's pixel budget.
#include <string>

#include "scene/gltf_loader.h"
#include "scene/gltf_reader.h"

namespace shadelab {

// Throws shadelab::Error naming `file` for anything broken; its warnings join the document's.
LoadedScene buildGltfScene(GltfDocument document, const std::string& file,
                           const GltfLoadOptions& options);

} // namespace shadelab
