#pragma once
// The loader's accessor reader (Filament's ResourceLoader side): a checked glTF model's
// accessors decoded into numbers, each read checked against its buffer view and buffer before
// anything is allocated for it, sparse substitutions applied, and every read charged to the
// file's budget of decoded values (gltf_loader.h, decodedValueBudget). Internal to the loader:
// scene/gltf_scene_builder.cpp reads its meshes through it.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

#include "core/error.h"

namespace shadelab {

// The one shape of a loader refusal: the file, then the problem.
template <typename... Args>
[[noreturn]] void failInFile(const std::string& file, fmt::format_string<Args...> format,
                             Args&&... args) {
    throw Error("{}: {}", file, fmt::format(format, std::forward<Args>(args)...));
}

class GltfAccessorReader {
public:
    // `inputBytes`: the model file and every file it made shadelab read (the budget grows with
    // it).
    GltfAccessorReader(const tinygltf::Model& model, std::string file, std::uint64_t inputBytes);

    // Every element of accessor `index`, its `components` per element, as numbers (normalised
    // integers mapped as glTF says). `what` names the read in messages.
    std::vector<double> readAccessor(int index, int& components, const std::string& what);
    // The same, refused unless it has `components` per element.
    std::vector<float> readFloats(int index, int components, const std::string& what);
    // An index accessor: unsigned integer scalars.
    std::vector<std::uint32_t> readIndices(int index, const std::string& what);

    // Refuses unless `count` elements of `elementSize` bytes, `stride` apart from byte `offset`,
    // lie inside buffer view `bufferViewIndex` and the view inside its buffer.
    void checkBufferRange(int bufferViewIndex, std::size_t offset, std::size_t stride,
                          std::size_t count, std::size_t elementSize,
                          const std::string& what) const;

private:
    template <typename... Args>
    [[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) const {
        failInFile(file_, format, std::forward<Args>(args)...);
    }

    struct Layout; // where an accessor's elements lie and how each is encoded
    Layout checkedLayout(int index, const std::string& label) const;
    void decodeDense(const Layout& layout, std::vector<double>& values) const;
    void applySparse(const Layout& layout, const std::string& label,
                     std::vector<double>& values) const;
    void chargeValues(std::uint64_t values, const std::string& what);

    const tinygltf::Model& model_;
    std::string file_;
    std::uint64_t inputBytes_;
    std::uint64_t
        valuesLeft_; // decoded accessor values the file may still ask for (reads charge it)
};

} // namespace shadelab
