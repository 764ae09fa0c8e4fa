#pragma once
// The bound of one block of the fewer-triangles drawing (docs/auto.md "Fewer triangles",
// choice/simplified_bound.h has the derivation): how far Phong on the block's coarse triangles
// can be from Phong on the mesh's own cells, in steps, for a view.
#include <cstddef>
#include <optional>
#include <vector>

#include "choice/chart_data.h"
#include "choice/normal_angles.h"
#include "choice/triangle_bound.h"
#include "scene/coarse_grid.h"
#include "shading/frame.h"

namespace shadelab::choice {

// The view: the mesh's vertices in eye space, which cells face the eye, the scale of the
// instance (a similarity), the lights.
struct View {
    const Frame& frame;
    std::vector<vec3> positionEye, normalEye; // per vertex (float: what the bound asks of them)
    std::vector<std::vector<char>> cellFront, cellBack; // per chart, per cell: all its triangles
    bool doubleSided = false;
    double scale = 1.0;
    bool mirrored = false;
    double steps = 0.0; // 255 x the largest texel
};

// Whether the instance's eyeFromModel is a rotation times a scale (angles kept, lengths scaled):
// the scale, or none.
std::optional<double> similarityScale(const dmat4& eyeFromModel);

// The view of the mesh as `instance` in `frame`: every vertex in eye space (two threads), which
// cells face the eye and which away.
View makeView(const MeshCharts& m, const Scene& scene, const Mesh& mesh, const Instance& instance,
              const Frame& frame, double scale, int threads);

// Why a block keeps its cells (SimplifiedBlocks counts them).
enum class Kept : char { No, Contour, Sheet, Budget };

// A block's bound in steps, and how far a ray runs between its two surfaces (eye space).
struct BlockBound {
    double steps = kNoBound;
    double run = kNoBound;
    Kept why = Kept::Budget; // where steps is infinite
    bool culled = false;     // facing away in both drawings: nothing drawn, no depth written
    bool bounded = false;    // computed (a first bound is computed where it is asked for)
};

// A block's bound drawn as `outline` says (its corners alone, or a fan onto more of them).
BlockBound blockBound(const MeshCharts& m, const View& view, std::size_t chart, int r0, int c0,
                      int s, const std::vector<ChartVertex>& outline,
                      const PredictOptions& options);

// The outline of a block drawn as its corners alone.
std::vector<ChartVertex> cornersOf(int r0, int c0, int s);

} // namespace shadelab::choice
