#pragma once
// Whole scenes from a formula, named by a short spec (the --procedural option of render,
// compare, view and bench): the committed assets' shapes and materials at any tessellation,
// each mesh carrying its analytic surface for the exact renderer.
//   sphere:S    a UV sphere of S segments around and S/2 rings (sphere:SxR for R rings)
//   torus:M     a torus (major radius 1, minor 0.35) of M x M/2 segments (torus:MxN)
//   plane:N     the checker-textured plane (half extent 2) in N x N quads
//   teapot:N    Newell's teapot, N x N quads per patch
//   cube        the cube (faceted: flat shading is exact on it)
#include <string>

#include "scene/scene.h"

namespace shadelab {

struct ProceduralSpec {
    AnalyticSurface::Kind kind = AnalyticSurface::Kind::Sphere;
    bool cube = false;     // `cube`: no analytic surface, kind unused
    int tessellation = 16; // segments around (sphere, torus), quads per side (plane, teapot)
    int secondary = 0;     // rings (sphere), minor segments (torus); 0 = tessellation / 2
};

// Throws Error naming `--procedural SPEC` and what is wrong with it.
ProceduralSpec parseProceduralSpec(const std::string& spec);
std::string toString(const ProceduralSpec& spec); // "sphere:64x32"

Scene proceduralScene(const ProceduralSpec& spec);
inline Scene proceduralScene(const std::string& spec) {
    return proceduralScene(parseProceduralSpec(spec));
}

} // namespace shadelab
