#pragma once
// The same surface with fewer triangles (docs/auto.md "Fewer triangles"): a procedural mesh's
// charts (scene/grid_chart.h) with square blocks of s x s cells (s a power of two, each block
// aligned to its size) drawn as the two triangles of their four corners, where --mode auto's
// bound allows it (choice/simplified_bound.h); every other cell is drawn as it is. Nothing is
// moved or made up: a coarse block's triangles join vertices of the mesh, with their positions,
// normals and texture coordinates.
//
// No crack: every vertex a cell or a block uses as a corner is used by every block whose edge it
// lies on (a fan from the block's centre vertex onto its outline), so the two sides of an edge
// have the same vertices on it, whatever the sizes that meet there. A chart's border that does
// not wrap uses all its vertices (the teapot's patch seams, the plane's edge, the sphere's pole
// rings): borders are locked.
#include <array>
#include <cstdint>
#include <vector>

#include "scene/grid_chart.h"
#include "scene/scene.h"

namespace shadelab {

// Per chart, per cell (r * columns + c): the size (cells a side) of the coarse block whose first
// cell, its lowest row and column, this is; 0 for every other cell. Blocks do not overlap.
using CoarseBlocks = std::vector<std::vector<std::uint8_t>>;
CoarseBlocks noCoarseBlocks(const GridCharts& charts);

// Whether the block of `size` cells at (r0, c0) lies in its chart, every cell of it whole.
bool blockFits(const GridCharts& charts, std::size_t chart, int r0, int c0, int size);

// The vertices a drawing uses as corners, a wrapping chart's seam counted once: every corner of
// a cell drawn as it is and of a coarse block, and every vertex on a border that does not wrap.
// Using more only ever adds (a block made finer uses its corners still).
class UsedVertices {
public:
    UsedVertices(const GridCharts& charts, const CoarseBlocks& coarse);
    void useCorners(std::size_t chart, int r0, int c0, int size); // a block's, or a cell's (1)
    bool used(std::size_t chart, int r, int c) const;

private:
    std::size_t index(std::size_t chart, int r, int c) const;
    const GridCharts& charts_;
    std::vector<std::size_t> first_; // per chart, where its vertices start in used_
    std::vector<char> used_;
};

// A block's outline: its corners and every used vertex on its edges, counter-clockwise in (row,
// column) from (r0, c0): down its first column, along its last row, up its last column, back
// along its first row.
using ChartVertex = std::array<int, 2>; // (row, column)
std::vector<ChartVertex> blockOutline(const UsedVertices& used, std::size_t chart, int r0, int c0,
                                      int size);

// A triangle of a coarse block, its corners as the chart's (row, column), counter-clockwise as
// the builders' cells are.
using ChartTriangle = std::array<ChartVertex, 3>;
// The triangles that draw the block: its two corner triangles, split as its cells are, where
// its outline is its corners alone; else a fan from its centre vertex over the outline.
std::vector<ChartTriangle> coarseBlockTriangles(const std::vector<ChartVertex>& outline, int r0,
                                                int c0, int size);

// `mesh` drawn with `coarse` blocks: the coarse blocks' triangles, every other cell's own, and
// the triangles in no cell; only the vertices used, their values as they are. `charts` must be
// the mesh's.
Mesh coarseMesh(const Mesh& mesh, const GridCharts& charts, const CoarseBlocks& coarse);

} // namespace shadelab
