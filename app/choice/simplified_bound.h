#pragma once
// The prediction's simplified candidate (docs/auto.md "Fewer triangles"): a procedural mesh
// drawn in Phong with blocks of s x s cells (2 to 16, of every size at once) replaced by their
// corners' two triangles (scene/coarse_grid.h), where an a priori bound keeps every pixel within
// E steps of Phong on the mesh as it is, and no block at a contour or near another sheet, so that
// the outline is the mesh's own.
//
// The bound of a block, per pixel both drawings cover (derived in docs/auto.md): the pixel's ray
// meets the coarse surface at x_c, the point q of the chart, and the mesh at x_f.
// - The two normal fields at the same q differ by at most phi0: their unnormalised blends are
//   affine on each piece of the overlay of the coarse and the fine triangles, so the angle is
//   taken at the overlay's vertices (the fine vertices, and where a fan edge crosses a fine
//   edge), plus (2 spread)^3 / 8 for the normalised blends' uneven pace between them.
// - The surfaces at the same q are within G of each other (the same argument for positions), so
//   the ray runs at most G / cos(alpha) from x_c to the mesh (alpha: the ray's angle to the
//   coarse triangle), and x_f lies along the mesh from the mesh's point at q by at most the gap's
//   part across the centre normal, the rest of the gap tilted by the spread, and the run's sine;
//   there the mesh's normal turns by at most kappa per unit length (its triangles' Jacobians).
// - So the normals differ by phi = phi0 + kappa x that distance, V and L turn by at most the
//   ray's run over their distances, and each light's terms move by their Lipschitz constants:
//   diffuse by phi + dL, specular by a tHigh^(a - 1) (2 phi + dL + dV), tHigh the largest R.V
//   over the block.
#include <cstddef>
#include <optional>

#include "choice/candidate.h"
#include "choice/predict_refinement.h"
#include "choice/triangle_bound.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::choice {

// Whether simplifiedCandidate may find one for the instance: its mesh has a procedural
// layout, the normals are the file's, it is neither textured nor coloured per vertex, and the
// instance is a similarity. Where not, a choice of Phong by cost holds for every camera
// (viewer/auto_chooser.h).
bool maySimplify(const Scene& scene, std::size_t instance, const Frame& frame);

// The simplified candidate of the scene's instance `instance` in `frame` (in Phong), with its
// bound (the largest of its coarse blocks'), its triangles, its blocks and its cost; none where
// no block is coarse, the mesh has no chart (a file's mesh), the normals are not the file's,
// the material is textured or coloured per vertex, or the instance is not a similarity. A block
// is coarse where its bound is below `within`, every cell of it and around it faces the eye, and
// no other sheet of the mesh is nearer than the rays' runs (options.ignoreContours: the negative
// control, none of that asked and every ray taken head-on).
std::optional<Candidate> simplifiedCandidate(const Scene& scene, std::size_t instance,
                                             const Frame& frame, double within,
                                             const PrimitiveCost& cost,
                                             const PredictOptions& options);

} // namespace shadelab::choice
