// Libraries opened at run time: a missing one or a missing function is one line that says what
// to install; a present one hands out its functions.
#include <gtest/gtest.h>

#include <OpenImageIO/oiioversion.h>

#include "core/dynamic_library.h"
#include "core/error.h"
#include "core/image_library.h"

namespace shadelab {
namespace {

TEST(DynamicLibrary, AMissingLibraryNamesItselfAndThePackage) {
    try {
        DynamicLibrary::open("libshadelab-no-such-module.so", "--backend x", "shadelab-x");
        FAIL() << "opened a library that does not exist";
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("--backend x: cannot load libshadelab-no-such-module.so: ", 0), 0u)
            << message;
        EXPECT_NE(message.find("(install shadelab-x)"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(DynamicLibrary, FunctionsComeFromTheOpenedLibraryAndAMissingOneIsNamed) {
    const DynamicLibrary zlib = DynamicLibrary::open("libz.so.1", "test", "zlib1g");
    using Version = const char* (*)();
    EXPECT_STRNE(zlib.function<Version>("zlibVersion")(), "");
    try {
        zlib.symbol("shadelab_no_such_function");
        FAIL() << "found a function that does not exist";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "test: libz.so.1 has no function shadelab_no_such_function");
    }
}

TEST(ImageLibrary, TheModuleLoadsFromTheBuildAndReportsOpenImageIosVersion) {
    // The module is found through the test binary's RUNPATH, as shadelab's binary finds it.
    EXPECT_EQ(imageLibrary().version(), std::to_string(OIIO_VERSION_MAJOR) + "." +
                                            std::to_string(OIIO_VERSION_MINOR) + "." +
                                            std::to_string(OIIO_VERSION_PATCH));
}

} // namespace
} // namespace shadelab
