#pragma once
// Writing a whole file so that a reader never sees half of it: into a temporary file in the
// same folder, renamed over the target when complete. A failure removes the temporary and
// leaves any old file as it was.
#include <filesystem>
#include <string_view>

namespace shadelab {

// Creates missing parent folders. Throws Error naming the path.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

} // namespace shadelab
