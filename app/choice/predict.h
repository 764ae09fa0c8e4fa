#pragma once
// `--mode auto`'s prediction (issue 20, docs/auto.md "The a priori bound"): for every triangle
// of a primitive, an upper bound of how far flat and Gouraud shading can be from the lecture's
// Phong shading of the same mesh, from what is known before drawing (the triangle in eye space,
// how fast N, L, V and R turn across it, the shininess, the lights, the colours). It sets each
// triangle's subdivision level and each primitive's drawing without rendering anything.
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
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "choice/candidate.h"
#include "choice/cost_model.h"
#include "choice/draw_work.h"
#include "scene/scene.h"
#include "shading/drawing_choice.h"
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
    bool ignoreShininess =
        false; // a negative control: the lighting bounded as if the shininess were 2
    // Threads that bound the triangles (1 or 2): 2 where the machine has them and a mesh has
    // enough triangles to share; the viewer's chooser uses 1, leaving a core to the frame.
    int threads = 2;
};

// Per triangle of `mesh` drawn as `instance` in `frame` (normals as Gouraud and Phong use them:
// the caller passes withNormals(mesh, frame.normals)); kUnbounded where no bound holds (a spot
// light, a normal that can reach R = 0, shininess below 1, a discontinuity of the specular
// guard inside the triangle). A bound already below `enough` is not tightened further (the
// sampling and the pixel centres of TriangleBound::own are skipped).
std::vector<TriangleBound> boundTriangles(const Scene& scene, const Mesh& mesh,
                                          const Instance& instance, const Frame& frame,
                                          const PredictOptions& options = {}, double enough = 0.0);

// The pixels the primitive's front faces (both faces when double-sided) cover at most, from
// their screen-space areas (no occlusion, no clipping), at most the image's.
std::size_t predictedPixels(const Scene& scene, const Mesh& mesh, const Instance& instance,
                            const Frame& frame);

// A mesh's bounding box in model space (and what its vertices cost the vertex shader, which
// no camera changes), and the pixels of its window rectangle drawn as
// `instance` in `frame` (its eight corners', clipped to the image; the whole image where a
// corner is behind the eye): at least what the primitive can cover.
struct ModelBox {
    dvec3 low{0.0}, high{0.0};
    bool empty = true;
    double vertexRuns = 0.0; // the vertex shader's runs over the mesh (choice::vertexShaderRuns)
};
ModelBox modelBox(const Mesh& mesh);
std::size_t boxPixels(const ModelBox& box, const Instance& instance, const Frame& frame);

// Whether Phong costs no more than flat and Gouraud with the mesh as it is, with up to
// `pixels` blocks and halves shaded (the costs are linear in the counts: both ends are checked;
// what the triangles cost is the same in every mode). Then Phong is the prediction's choice without
// bounding anything: predictDrawing checks it for the primitive's boxPixels, and so can a viewer
// whose camera moved, without predicting.
bool phongCheapestUpTo(const Scene& scene, const Mesh& mesh, const Frame& frame,
                       const ModelBox& box, std::size_t pixels, const CostModel& cost);

// The prediction for a primitive: each drawing's bound (Candidate::bound; `largest` is -1, as
// nothing is drawn), within budget when bound < E (then rounding keeps every pixel within E),
// its cost, and the cheapest.
struct Prediction {
    std::vector<Candidate> candidates; // flat, gouraud, gouraud refined (if any), phong
    std::size_t pixels = 0;
    std::size_t chosen = 0;
};
Prediction predictDrawing(const Scene& scene, std::size_t instance, const Frame& phongFrame,
                          int budget, const CostModel& cost, const PredictOptions& options = {});

} // namespace shadelab::choice
