#pragma once
// The prediction's simplified candidate for a mesh from a file (docs/auto.md "Fewer triangles:
// meshes from files"): each patch (scene/mesh_patches.h) drawn at the coarsest of its
// meshoptimizer levels whose a priori bound keeps every pixel within E steps of Phong on the
// mesh as it is, the rest as they are; no patch at a contour or near another sheet, so that the
// outline is the mesh's own.
//
// The bound of a patch's level, per pixel both drawings cover: the pixel's ray meets the level
// at x_c, over the point q of the patch's plane, and the mesh at x_f (choice/patch_data.h has
// what does not depend on the view).
// - Both drawings lie over the plane once (every face within 78 degrees of its axis, the border
//   one simple loop, the same at every level), so q names one point of each. Their normals'
//   unnormalised blends and their positions are affine on each piece of the overlay of the two
//   triangulations over the plane, so the normals' angle phi0 and the surfaces' distance G at
//   the same q are taken at the overlay's vertices, with the grid's remainder for the arc the
//   normals move along on one overlay piece, cubed over 8.
// - The ray leaves the level, along the axis, at a rate of at least cos(alpha) (its least
//   cosine to the level's faces), and the mesh is within G of the level along the axis: it meets
//   the mesh within G / cos(alpha) of x_c, the run.
// - x_f lies at most the run's part across the axis, run (sin(alpha) + the level's tilt), over
//   cos(the mesh's tilt), along the mesh from the mesh's point over q; while that stays within the
//   patch's ring, the normals there turn by at most kappa per unit length (the triangles'
//   Jacobians). So phi = phi0 + kappa x that distance.
// - Each light's terms move by their Lipschitz constants (choice/light_terms.h).
#include <cstddef>
#include <optional>

#include "choice/candidate.h"
#include "choice/predict_refinement.h"
#include "choice/triangle_bound.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::choice {

// The candidate of the scene's instance `instance` (a similarity of `scale`) in `frame`, in
// Phong, with its bound (its simplified patches' largest), its triangles, its patches (in
// `blocks`, of kind patches) and its cost; none where no patch is simplified.
std::optional<Candidate> patchCandidate(const Scene& scene, std::size_t instance,
                                        const Frame& frame, double scale, double within,
                                        const PrimitiveCost& cost, const PredictOptions& options);

} // namespace shadelab::choice
