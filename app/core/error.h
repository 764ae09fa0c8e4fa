#pragma once
// A failure the user can act on: bad input file, bad option, a backend that cannot start.
// what() is one line that names the file or option and the problem; the CLI prints it and
// exits non-zero. Programming errors are not Errors: they stay asserts.
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace shadelab {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}

    template <typename... Args>
    explicit Error(fmt::format_string<Args...> format, Args&&... args)
        : std::runtime_error(fmt::format(format, std::forward<Args>(args)...)) {}
};

} // namespace shadelab
