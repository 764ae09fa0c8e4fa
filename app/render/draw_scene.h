#pragma once
// A backend as --mode auto's measured choice draws (choice/refine.h's DrawScene): a fresh
// renderer of the backend per image, on the shared GPU contexts. Here, not in choice/, as choice
// sits below the backend registry.
#include "choice/refine.h"
#include "render/scene_renderer.h"

namespace shadelab::render {

// Draws each scene with a new renderer of `backend` (its options copied), on `contexts`, which
// must outlive the function.
choice::DrawScene drawSceneOn(BackendKind backend, const BackendOptions& options,
                              GpuContexts& contexts);

} // namespace shadelab::render
