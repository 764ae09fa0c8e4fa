#pragma once
// The message a call throws: a refusal's text is what a test holds to, so each test reads it
// through this one helper.
#include <string>

#include "core/error.h"

namespace shadelab::test {

// The Error's what() of running `call`, or "" when it returns without throwing. Any other
// exception passes through, so a crash of another kind fails the test rather than reading as
// a refusal.
template <typename Call> std::string errorMessageOf(Call&& call) {
    try {
        call();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

} // namespace shadelab::test
