// The one renderer interface (app/render/scene_renderer.h): every backend, made by name through
// the registry, draws the same way; draw() then readBack() is render(); a GPU renderer on a
// shared context draws what one on its own context draws.
#include <gtest/gtest.h>

#include "core/error.h"
#include "gpu/platform/context.h"
#include "render/scene_renderer.h"
#include "scene/builtin_scene.h"
#include "scene/procedural_scene.h"

namespace shadelab {
namespace {

Frame frameOf(const Scene& scene) {
    RenderSettings settings;
    settings.width = 96;
    settings.height = 72;
    settings.mode = ShadingMode::Phong;
    return resolveFrame(scene, settings);
}

TEST(SceneRenderer, EveryBackendDrawsThroughTheOneInterface) {
    const Scene scene = proceduralScene("sphere:16");
    const Frame frame = frameOf(scene);
    for (const std::string& name : render::backendNames()) {
        const render::BackendKind kind = render::parseBackendName(name, "test");
        if (kind == render::BackendKind::Osmesa && !gpu::backendCompiledIn(gpu::Backend::Osmesa))
            continue;
        SCOPED_TRACE(name);
        render::BackendOptions options;
        options.exact.samplesPerAxis = 1;
        const auto renderer = render::makeSceneRenderer(kind, scene, options);
        EXPECT_EQ(renderer->description().rfind(name + ": ", 0), 0u) << renderer->description();
        const Image rendered = renderer->render(frame);
        ASSERT_EQ(rendered.width(), 96);
        ASSERT_EQ(rendered.height(), 72);
        // The sphere is drawn in the middle, the clear colour is in the corner.
        EXPECT_EQ(rendered.at(48, 36).a, 255);
        EXPECT_NE(rendered.at(48, 36), rendered.at(0, 0));
        // render() is draw() then readBack(): what the bench times and reads apart.
        renderer->makeCurrent();
        renderer->draw(frame);
        EXPECT_EQ(renderer->readBack(frame), rendered);
    }
}

TEST(SceneRenderer, ASharedContextDrawsWhatAnOwnContextDraws) {
    const Scene scene = builtinScene();
    const Frame frame = frameOf(scene);
    render::GpuContexts shared;
    const Image own = render::makeSceneRenderer(render::BackendKind::Egl, scene)->render(frame);
    const auto first = render::makeSceneRenderer(render::BackendKind::Egl, scene, {}, &shared);
    const auto second = render::makeSceneRenderer(render::BackendKind::Egl, scene, {}, &shared);
    EXPECT_EQ(first->render(frame), own);
    EXPECT_EQ(second->render(frame), own);
    EXPECT_EQ(&shared.get(render::BackendKind::Egl),
              &shared.get(render::BackendKind::Egl)); // one context
}

TEST(BackendNames, OneParserWithOneRefusal) {
    EXPECT_EQ(render::parseBackendName("osmesa", "--backend"), render::BackendKind::Osmesa);
    try {
        render::parseBackendName("osmsa", "--backends");
        ADD_FAILURE() << "osmsa was accepted";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--backends: 'osmsa' is not one of egl, egl:llvmpipe, egl:softpipe, "
                               "egl:zink, osmesa, cpu or exact; did you mean 'osmesa'?");
    }
    EXPECT_EQ(render::parseBackendName("cpu", "--backend"), render::BackendKind::Cpu);
    try {
        render::parseBackendName("gpu", "--backend");
        ADD_FAILURE() << "gpu was accepted";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--backend: 'gpu' is not one of egl, egl:llvmpipe, egl:softpipe, "
                               "egl:zink, osmesa, cpu or exact; did you mean 'cpu'?");
    }
}

// Two Mesa drivers live in one process, each on its own EGL display and each its own renderer
// (issue 41); a third is refused in one line while both are held, and GpuContexts makes room
// for it by closing the least recently used, its renderers first.
TEST(Drivers, TwoAtOnceAndAThirdByClosingTheLeastUsed) {
    const Scene scene = proceduralScene("sphere:8");
    const Frame frame = frameOf(scene);
    {
        const auto llvmpipe = render::makeSceneRenderer(render::BackendKind::EglLlvmpipe, scene);
        const auto softpipe = render::makeSceneRenderer(render::BackendKind::EglSoftpipe, scene);
        EXPECT_NE(llvmpipe->description().find(", llvmpipe"), std::string::npos);
        EXPECT_NE(softpipe->description().find(", softpipe"), std::string::npos);
        // Drawn in turn, each stays its own driver: both draw the sphere, and their contexts,
        // made current one after the other, still name their own renderers.
        for (auto* renderer : {llvmpipe.get(), softpipe.get(), llvmpipe.get()}) {
            const Image image = renderer->render(frame);
            EXPECT_EQ(image.at(48, 36).a, 255) << renderer->description();
        }
        render::GpuContexts both;
        for (int turn = 0; turn < 2; ++turn)
            for (const auto& [kind, name] :
                 {std::pair{render::BackendKind::EglLlvmpipe, "llvmpipe"},
                  std::pair{render::BackendKind::EglSoftpipe, "softpipe"}}) {
                const gpu::Context& context = both.get(kind);
                context.makeCurrent();
                EXPECT_TRUE(gpu::rendererIs(
                    render::glDriverOf(kind),
                    reinterpret_cast<const char*>(context.gl().GetString(GL_RENDERER))))
                    << name << " on turn " << turn;
            }
        try {
            render::makeSceneRenderer(render::BackendKind::EglZink, scene);
            ADD_FAILURE() << "a third driver was started while two displays were held";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("a third needs another process"),
                      std::string::npos)
                << e.what();
        }
    }
    render::GpuContexts contexts;
    std::vector<render::BackendKind> closed;
    for (render::BackendKind kind :
         {render::BackendKind::EglLlvmpipe, render::BackendKind::EglSoftpipe,
          render::BackendKind::EglZink, render::BackendKind::EglLlvmpipe}) {
        contexts.makeRoomFor(kind, [&](render::BackendKind c) { closed.push_back(c); });
        const auto renderer = render::makeSceneRenderer(kind, scene, {}, &contexts);
        const std::string driver = render::toString(kind);
        EXPECT_NE(renderer->description().find(driver.substr(4)), std::string::npos)
            << renderer->description();
    }
    // zink closed llvmpipe (used first), llvmpipe again closed softpipe.
    EXPECT_EQ(closed,
              (std::vector{render::BackendKind::EglLlvmpipe, render::BackendKind::EglSoftpipe}));
}

} // namespace
} // namespace shadelab
