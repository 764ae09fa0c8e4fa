#pragma once
// The glTF 2.0 document checked against the specification, before tinygltf reads it: every
// property that tinygltf reads or shadelab uses must have its type, its range and, for an index,
// an object to point at. A violation is refused in one line naming its JSON pointer, as
// Khronos' glTF-Validator reports it ("model.gltf: /meshes/0/primitives: must be an array, is
// an object"); where the property is cosmetic (a name) the line is a warning and loading goes
// on. docs/hostile.md lists the rules.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shadelab {

// The most elements glTF's arrays may hold together (nodes, meshes, accessors, materials, lights,
// ...): tinygltf builds an object of up to 2.3 KB for each.
inline constexpr std::size_t kMaxGltfElements = std::size_t{1} << 21;

// The extensions shadelab reads; a file that requires another is refused first of all.
bool isSupportedExtension(const std::string& name);

// Throws shadelab::Error for the first violation; appends warnings for cosmetic ones.
void checkGltfSchema(const nlohmann::json& document, const std::string& file,
                     std::vector<std::string>& warnings);

} // namespace shadelab
