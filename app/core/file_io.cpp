#include "core/file_io.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>

#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"

namespace shadelab {
namespace fs = std::filesystem;

void writeFileAtomically(const fs::path& path, std::string_view bytes) {
    static std::atomic<unsigned> counter{0};
    std::error_code ec;
    if (path.has_parent_path()) {
        fs::create_directories(path.parent_path(), ec);
        if (ec) throw Error("{}: cannot create its folder: {}", path.string(), ec.message());
    }
    const fs::path temporary = path.parent_path() / fmt::format(".{}.{}.{}.tmp", path.filename().string(),
                                                                ::getpid(), counter++);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) {
            const std::string problem = std::strerror(errno);
            fs::remove(temporary, ec);
            throw Error("{}: cannot write: {}", path.string(), problem);
        }
    }
    fs::rename(temporary, path, ec);
    if (ec) {
        const std::string problem = ec.message();
        fs::remove(temporary, ec);
        throw Error("{}: cannot write: {}", path.string(), problem);
    }
}

} // namespace shadelab
