#pragma once
// A mesh seen from the eye, for the fewer-triangles bounds (choice/block_bound.h,
// choice/patch_bound.h): every vertex in eye space, and how each triangle faces the eye.
#include <vector>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::choice {

struct EyeMesh {
    std::vector<vec3> positionEye, normalEye; // per vertex (float: what the bounds ask of them)
    // Per triangle, as the rasteriser's window-space area says: 1 front, 0 back, 2 edge-on or
    // crossing the eye plane.
    std::vector<char> facing;
    bool mirrored = false; // the instance's determinant is negative: the windings turn
};

// `mesh` as `instance` in `frame`, on two threads (`threads`).
EyeMesh eyeMesh(const Mesh& mesh, const Instance& instance, const Frame& frame, int threads);

} // namespace shadelab::choice
