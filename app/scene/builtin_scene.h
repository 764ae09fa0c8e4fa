#pragma once
#include "scene/scene.h"

namespace shadelab {

// The scene drawn when no MODEL is given: the lecture's point in one picture. A coarse
// (16 x 8) shiny sphere, so flat shading shows its facets, Gouraud shading smears or misses
// the highlight that falls inside a triangle, and Phong shading draws it round. The same mesh
// and material as assets/sphere.gltf.
Scene builtinScene();

} // namespace shadelab
