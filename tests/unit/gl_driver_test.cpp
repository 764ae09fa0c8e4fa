// Mesa's software drivers asked for by name (gpu/platform/context.h, issue 41).
#include <gtest/gtest.h>

#include "gpu/platform/context.h"

namespace shadelab::gpu {
namespace {

// A driver asked for by name is held to GL_RENDERER's first word (issue 41): zink's names the
// Vulkan driver it runs on, and llvmpipe's does not pass for softpipe (the negative control).
TEST(GlDrivers, ARendererIsTheDriverItsFirstWordNames) {
    EXPECT_TRUE(rendererIs(GlDriver::Llvmpipe, "llvmpipe (LLVM 15.0.6, 256 bits)"));
    EXPECT_TRUE(rendererIs(GlDriver::Softpipe, "softpipe"));
    EXPECT_TRUE(rendererIs(GlDriver::Zink, "zink (llvmpipe (LLVM 15.0.6, 256 bits))"));
    EXPECT_FALSE(rendererIs(GlDriver::Softpipe, "llvmpipe (LLVM 15.0.6, 256 bits)"));
    EXPECT_FALSE(rendererIs(GlDriver::Llvmpipe, "zink (llvmpipe (LLVM 15.0.6, 256 bits))"));
    EXPECT_FALSE(rendererIs(GlDriver::Softpipe, "softpipex"));
    EXPECT_STREQ(toString(GlDriver::Zink), "zink");
}

} // namespace
} // namespace shadelab::gpu
