// GL errors are reported with the call that caused them and, through KHR_debug, the driver's
// own words.
#include <gtest/gtest.h>

#include "core/error.h"
#include "support/render_helpers.h"

namespace shadelab {
namespace {

class GlErrors : public ::testing::TestWithParam<gpu::Backend> {};

TEST_P(GlErrors, AnErrorNamesTheCallAndTheDriversMessage) {
    auto context = test::contextOrSkip(GetParam());
    if (!context) GTEST_SKIP() << "not built";
    const gpu::GlApi& gl = context->gl();
    EXPECT_NE(gl.DebugMessageCallback, nullptr) << "llvmpipe has KHR_debug";
    gl.check("a clean state"); // nothing recorded: no throw
    gl.Enable(0x1234);         // not a capability
    try {
        gl.check("enabling capability 0x1234");
        FAIL() << "no error";
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(
            message.rfind("enabling capability 0x1234: GL error 0x0500 (GL_INVALID_ENUM): ", 0), 0u)
            << message;
        EXPECT_GT(
            message.size(),
            std::string("enabling capability 0x1234: GL error 0x0500 (GL_INVALID_ENUM): ").size());
    }
    gl.check("after the report"); // the error was consumed
}

INSTANTIATE_TEST_SUITE_P(Backends, GlErrors,
                         ::testing::Values(gpu::Backend::Egl, gpu::Backend::Osmesa),
                         [](const ::testing::TestParamInfo<gpu::Backend>& backend) {
                             return std::string(gpu::toString(backend.param));
                         });

} // namespace
} // namespace shadelab
