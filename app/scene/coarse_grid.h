#pragma once
// The same surface with fewer triangles (docs/auto.md "Fewer triangles"): a procedural mesh's
// charts (scene/grid_chart.h) cut into blocks of s x s cells, and each block drawn either as
// its cells' own triangles or, where --mode auto's bound allows it (choice/simplified_bound.h),
// as the two triangles of its four corners. Nothing is moved or made up: a coarse block's
// triangles join vertices of the mesh, with their positions, normals and texture coordinates.
//
// No crack where a coarse block meets a finer one: the coarse block keeps every vertex of the
// edge they share (a fan from its centre vertex onto its outline), so both sides have the same
// edges there. A chart's border that does not wrap is kept whole the same way (the teapot's
// patch seams, the plane's edge, the sphere's pole rings): borders are locked.
#include <array>
#include <cstdint>
#include <vector>

#include "scene/grid_chart.h"
#include "scene/scene.h"

namespace shadelab {

// A block's place and its neighbours' kinds; blocks tile each chart from cell (0, 0), and the
// cells past the last whole block are never coarse.
struct BlockGrid {
    int size = 2; // cells a side
    struct Chart {
        int rows = 0, columns = 0; // whole blocks
    };
    std::vector<Chart> charts;
};
BlockGrid blockGrid(const GridCharts& charts, int size);

// Per chart, per block (row * columns + column): 1 where the block is drawn coarse.
using CoarseBlocks = std::vector<std::vector<char>>;

// Which of a coarse block's edges keep their inner vertices: bit 0 its first column, 1 its last
// row, 2 its last column, 3 its first row; set where the neighbour across is not coarse, or there
// is none (a border that does not wrap).
unsigned keptEdges(const GridCharts& charts, const BlockGrid& blocks, const CoarseBlocks& coarse,
                   std::size_t chart, int blockRow, int blockColumn);

// A triangle of a coarse block, its corners as the chart's (row, column), counter-clockwise as
// the builders' cells are.
using ChartTriangle = std::array<std::array<int, 2>, 3>;
// The triangles that draw block (blockRow, blockColumn) coarse with `kept` edges: its two
// corner triangles, or a fan from its centre vertex when an edge keeps its vertices.
std::vector<ChartTriangle> coarseBlockTriangles(const BlockGrid& blocks, int blockRow,
                                                int blockColumn, unsigned kept);

// `mesh` drawn with `coarse` blocks: the coarse blocks' triangles, every other cell's own, and
// the triangles in no cell; only the vertices used, their values as they are. `charts` and
// `blocks` must be the mesh's.
Mesh coarseMesh(const Mesh& mesh, const GridCharts& charts, const BlockGrid& blocks,
                const CoarseBlocks& coarse);

} // namespace shadelab
