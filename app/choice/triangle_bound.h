#pragma once
// The a priori bound of `--mode auto`'s prediction (docs/auto.md "The a priori bound"): for a
// triangle in eye space, an upper bound of how far flat and Gouraud shading can be from the
// lecture's Phong shading of it, from how fast N, L, V and R turn across it, the shininess, the
// lights and the colours. choice/predict.h uses it for every triangle of a primitive.
//
// The bound (derived in docs/auto.md): Phong and Gouraud interpolate with the same
// perspective-correct barycentrics, so in a triangle Gouraud is the linear interpolation of
// Phong's lighting F at the corners, and its error is F's interpolation error:
//     |F - I F| <= M rho^2 / 2 + K rho
// where M bounds the second derivative of F's smooth terms along the triangle, K the first
// derivative of the terms with a kink inside it (max(N.L, 0) where N.L changes sign), and rho^2
// is the largest value of sum_i b_i |x - x_i|^2 over the triangle (its circumradius squared
// when it is acute, a quarter of its longest edge squared otherwise).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::choice {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// A term of the lighting (the diffuse or the specular part, summed over the lights): its
// interpolation error on a piece of size rho is at most smooth rho^2 + kinked rho, and never
// more than the term's range over the triangle (Gouraud's value is a blend of corner values).
struct TermBound {
    double smooth = 0.0; // M / 2, steps per squared eye-space unit
    double kinked = 0.0; // K, steps per eye-space unit
    double range = 0.0;  // steps

    // A step inside (the specular guard) leaves only the range: smooth or kinked is infinite.
    double at(double rho) const {
        if (!std::isfinite(smooth) || !std::isfinite(kinked)) return range;
        return std::min(smooth * rho * rho + kinked * rho, range);
    }
};

// One triangle's bound, in 8-bit steps, as a function of the size of the pieces it is cut into.
struct TriangleBound {
    TermBound diffuse, specular;
    double rho = 0.0;  // the triangle's own rho, eye-space units
    double flat = 0.0; // flat shading's bound over the whole triangle
    // Gouraud's bound on the triangle as it is: gouraud(rho), or, where that is not small, the
    // error F - I F evaluated on a grid of kSampleGrid x kSampleGrid over the triangle plus
    // the bound of the grid's triangles (rho / kSampleGrid) between them, whichever is less.
    double own = 0.0;

    // Gouraud's bound on a piece of this triangle whose rho is `pieceRho`.
    double gouraud(double pieceRho) const { return diffuse.at(pieceRho) + specular.at(pieceRho); }
};

inline constexpr int kSampleGrid = 8;

struct PredictOptions {
    // a negative control: the lighting bounded as if the shininess were 2
    bool ignoreShininess = false;
    // a negative control: simplified blocks chosen without asking whether they face the eye, so
    // a contour may lie inside a coarse block (choice/simplified_bound.h)
    bool ignoreContours = false;
    // Threads that bound the triangles (1 or 2): 2 where the machine has them and a mesh has
    // enough triangles to share; the viewer's chooser uses 1, leaving a core to the frame.
    int threads = 2;
};

// The largest colour a texel of the primitive can have: baseColorFactor x texture (<= 1) x
// COLOR_0.
double largestTexel(const Scene& scene, const Mesh& mesh);

// Per triangle of `mesh` drawn as `instance` in `frame` (normals as Gouraud and Phong use them:
// the caller passes withNormals(mesh, frame.normals)); kUnbounded where no bound holds (a spot
// light, a normal that can reach R = 0, shininess below 1, a discontinuity of the specular
// guard inside the triangle). A bound already below `enough` is not tightened further (the
// sampling and the pixel centres of TriangleBound::own are skipped).
std::vector<TriangleBound> boundTriangles(const Scene& scene, const Mesh& mesh,
                                          const Instance& instance, const Frame& frame,
                                          const PredictOptions& options = {}, double enough = 0.0);

// A refined piece lies inside its parent, under the same interpolated normal field, so the
// parent's derivative bounds hold on it: its Gouraud bound is at most the parent's terms at the
// piece's own rho. Only pieces that this does not settle are bounded themselves.
struct PieceParents {
    const std::vector<TriangleBound>* bounds = nullptr;
    const std::vector<std::uint32_t>* ofPiece = nullptr;
    // parents drawn in Phong: their pieces are Phong's own (bound 0)
    const std::vector<char>* phong = nullptr;
};

// boundTriangles for the pieces of a cut mesh (scene/subdivision.h), each settled by its
// parent's bound where that is enough; a piece of a parent drawn in Phong is left 0, and a
// piece settled by its parent has no flat bound (kUnbounded: not asked of a piece).
std::vector<TriangleBound> boundPieces(const Scene& scene, const Mesh& mesh,
                                       const Instance& instance, const Frame& frame,
                                       const PredictOptions& options, double enough,
                                       const PieceParents& parents);

} // namespace shadelab::choice
