#pragma once
// What `--mode auto` decides for each instance, and the scene and frame that draw it
// (docs/auto.md): a mode, and for Gouraud a subdivision level per triangle (scene/subdivision.h).
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab {

struct DrawingChoice {
    ShadingMode mode = ShadingMode::Phong;
    std::vector<int> levels; // Gouraud only: per triangle of the instance's mesh; empty: as it is
    // Gouraud only: per triangle of the mesh, 1 where that triangle is drawn in Phong instead (a
    // mixed drawing: Gouraud where it converges cheaply, Phong where it cannot, e.g. around a
    // zero normal); empty: none.
    std::vector<char> phong{};
    // Cut without cutting the contours of the frame's view (subdivide's `facing`): what the
    // prediction draws, since it cannot see what lies behind a contour whose cut points move a
    // pixel centre across it by rounding; the oracle measures that and may cut them.
    bool contoursWhole = false;
    // Drawn instead of the instance's mesh, in `mode` (Phong): the same surface with fewer
    // triangles (scene/coarse_grid.h), shared by every copy of the choice; null: the mesh as it
    // is.
    std::shared_ptr<const Mesh> simplified{};

    bool subdivides() const;
    bool simplifies() const { return simplified != nullptr; }
    bool asGiven() const { return !subdivides() && !mixed() && !simplifies(); } // the mesh as it is
    bool plainPhong() const { return mode == ShadingMode::Phong && asGiven(); } // auto's reference
    bool mixed() const;             // some triangles in Phong
    std::size_t phongCount() const; // how many
};

// Each triangle of `mesh`, drawn as `instance`, in `frame`'s window: twice its area in pixels,
// positive where it faces the eye (counter-clockwise, clockwise where the instance mirrors),
// negative where it faces away, NaN where it crosses the eye plane.
std::vector<double> windowAreas2(const Mesh& mesh, const Instance& instance, const Frame& frame);

// How each triangle faces the eye, from windowAreas2: 1 front, 0 back, 2 edge-on or crossing
// the eye plane (subdivide's `facing`: contour edges are not cut).
std::vector<char> windowFacing(const Mesh& mesh, const Instance& instance, const Frame& frame);

// The meshes a choice that subdivides or mixes draws for `instance` in `frame`: the cut mesh
// (a mixed choice: its Gouraud part) and, for a mixed choice, its Phong part, sharing every
// vertex where they meet. What withChoices appends; the cost model prices the same meshes.
struct ChosenMeshes {
    Mesh drawn;
    std::optional<Mesh> phongPart;
};
ChosenMeshes chosenMeshes(const Scene& scene, const Instance& instance, const Frame& frame,
                          const DrawingChoice& choice);

// `scene` with each instance drawn as `choices` says (one per instance): a simplified choice's
// instance draws its mesh (appended); an instance whose choice subdivides gets a mesh of its own,
// cut with the normal matrix it has in `frame` (Phong's normals depend on it) and appended to the
// meshes; the originals stay. A mixed choice's cut mesh is split in two that share every vertex (no
// crack where they meet): the instance draws the Gouraud part, and an instance appended after the
// scene's own draws the Phong part. `frame`'s instanceModes are set to the chosen modes (Phong for
// the appended). Throws Error when a choice does not fit its mesh.
Scene withChoices(Scene scene, Frame& frame, std::span<const DrawingChoice> choices);

} // namespace shadelab
