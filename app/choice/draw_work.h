#pragma once
// What a draw asks of the rasteriser, counted before drawing: the quantities the cost model's
// terms multiply (choice/cost_model.h, docs/auto.md "The cost model"). llvmpipe runs the vertex
// shader per vertex, sets up and bins each triangle that survives culling into every 64 x 64
// tile its bounding box touches, and runs the fragment shader on 4 x 4 blocks of pixels, the
// whole block whenever one of its pixel centres is inside. So a long sliver costs the blocks
// along its length, not its area: what a count of triangles and covered pixels cannot see.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "scene/scene.h"
#include "shading/drawing_choice.h"
#include "shading/frame.h"

namespace shadelab::choice {

inline constexpr double kTileSize = 64.0; // llvmpipe's bin (TILE_SIZE)
inline constexpr double kBlockSize = 4.0; // the fragment shader's 4 x 4 block

struct DrawWork {
    double draws = 0.0; // draw calls
    // vertex shader invocations (vertexShaderRuns), not the mesh's vertex count
    double vertices = 0.0;
    double triangles = 0.0;  // triangles assembled (clipped, culled)
    double rasterised = 0.0; // of them set up and binned: facing the eye, on screen
    double tiles = 0.0;      // 64 x 64 tiles they touch, summed over the triangles
    double blocks = 0.0;     // 4 x 4 blocks with a pixel centre inside, summed over the triangles
    double halves = 0.0; // of their 4 x 2 halves, those with a pixel centre inside (an 8-wide step)
    // 4 x 4 blocks the triangles overlap, a pixel centre inside or not (edge-tested)
    double overlapped = 0.0;
    double pixels = 0.0; // pixels covered, summed over the triangles (overdraw counted)

    DrawWork& operator+=(const DrawWork& other);
};

// One triangle's part, from its window-space corners (pixels) in a width x height image:
// rasterised, and the pixels, 4 x 4 blocks, 4 x 2 halves and 64 x 64 tiles with a pixel centre
// inside (the other counts are left 0), found row by row: per band of rows (a block's 4, a
// half's 2), the columns its rows cover make the cells touched. The fragment shader steps through
// a block 8 pixels at a time (256-bit vectors) and skips a step with no pixel inside. The blocks
// it overlaps are counted per band from its extent at the band's edges and its corners inside:
// the rasteriser tests each, which is what a sliver thinner than a pixel costs. Exact for
// the pixels up to GL's tie rules; a band's columns are counted as one run (a convex shape's).
// Costs a step per row the triangle spans.
DrawWork triangleWork(const dvec2& a, const dvec2& b, const dvec2& c, int width, int height);

// How many times llvmpipe runs the vertex shader for an indexed triangle list (Mesa's draw
// module, draw_pt_vsplit): a draw of at most 1,024 indices whose range is no wider than its
// count fetches that range once; any other is cut into segments of 1,023 indices (whole
// triangles), each fetching through a 256-entry cache mapped by index modulo 256 and emptied
// per segment. So a mesh whose triangles reuse nearby indices shades each vertex about once,
// and a cut mesh, whose new vertices are numbered far from their neighbours', more often.
double vertexShaderRuns(std::span<const std::uint32_t> indices);

// A mesh drawn as `instance` in `frame`: each vertex's window position, and per triangle
// whether it is drawn (facing the eye, or double-sided, and in front of the eye plane). Kept
// per vertex, not per corner: a million-triangle mesh's corners would be 48 MB to write.
struct WindowTriangles {
    const Mesh* mesh = nullptr;
    std::vector<dvec2> vertices; // per vertex of the mesh
    std::vector<char> drawn;     // per triangle
    std::array<dvec2, 3> corners(std::size_t triangle) const {
        const std::uint32_t* i = &mesh->indices[3 * triangle];
        return {vertices[i[0]], vertices[i[1]], vertices[i[2]]};
    }
    // The triangle's part (triangleWork) where it is drawn, else none.
    DrawWork work(std::size_t triangle, int width, int height) const;
};
WindowTriangles windowTriangles(const Mesh& mesh, const Instance& instance, const Frame& frame,
                                bool doubleSided);

// A whole draw of `mesh` as `instance`: one draw call, its vertex shader runs (three per
// triangle for flat, drawn unindexed), its triangles and their parts.
DrawWork meshWork(const Mesh& mesh, const Instance& instance, const Frame& frame, bool doubleSided,
                  ShadingMode mode);

// Each draw of a frame (shading/draw_plan.h's order) with what its shaders do, for the cost
// model: its mode, how many lights its shaders loop over, whether it samples a texture.
struct DrawShape {
    ShadingMode mode = ShadingMode::Phong;
    int lights = 1;
    bool textured = false;
    DrawWork work;
};
struct FrameWork {
    double imagePixels = 0.0; // cleared and written back, whatever is drawn
    std::vector<DrawShape> draws;
};
FrameWork frameWork(const Scene& scene, const Frame& frame);

// The shaders' shape of a draw of `mesh` in `frame` (work left empty).
DrawShape drawShape(const Scene& scene, const Mesh& mesh, const Frame& frame, ShadingMode mode);

// The draws `choice` makes of the scene's instance `instance` in `frame` (shading/drawing_choice.h:
// the mesh itself, or its cut, or a mixed drawing's two parts), each with its work.
std::vector<DrawShape> choiceDraws(const Scene& scene, std::size_t instance, const Frame& frame,
                                   const DrawingChoice& choice);

} // namespace shadelab::choice
