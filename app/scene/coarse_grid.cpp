#include "scene/coarse_grid.h"

namespace shadelab {

BlockGrid blockGrid(const GridCharts& charts, int size) {
    BlockGrid blocks;
    blocks.size = size;
    for (const GridChart& g : charts.charts)
        blocks.charts.push_back({g.rows / size, g.columns / size});
    return blocks;
}

namespace {

// Whether the block at (blockRow, blockColumn), stepped by (dr, dc), is coarse; a wrapping chart
// whose blocks tile it whole wraps round, anything else past the whole blocks is not coarse.
bool neighbourCoarse(const GridChart& g, const BlockGrid::Chart& b, int size,
                     const std::vector<char>& coarse, int blockRow, int blockColumn, int dr,
                     int dc) {
    int r = blockRow + dr, c = blockColumn + dc;
    if (r < 0 || r >= b.rows) {
        if (!g.wrapsRows || b.rows * size != g.rows) return false;
        r = (r + b.rows) % b.rows;
    }
    if (c < 0 || c >= b.columns) {
        if (!g.wrapsColumns || b.columns * size != g.columns) return false;
        c = (c + b.columns) % b.columns;
    }
    return coarse[static_cast<std::size_t>(r * b.columns + c)] != 0;
}

} // namespace

unsigned keptEdges(const GridCharts& charts, const BlockGrid& blocks, const CoarseBlocks& coarse,
                   std::size_t chart, int blockRow, int blockColumn) {
    const GridChart& g = charts.charts[chart];
    const BlockGrid::Chart& b = blocks.charts[chart];
    const auto across = [&](int dr, int dc) {
        return neighbourCoarse(g, b, blocks.size, coarse[chart], blockRow, blockColumn, dr, dc);
    };
    unsigned kept = 0;
    if (!across(0, -1)) kept |= 1u;
    if (!across(1, 0)) kept |= 2u;
    if (!across(0, 1)) kept |= 4u;
    if (!across(-1, 0)) kept |= 8u;
    return kept;
}

std::vector<ChartTriangle> coarseBlockTriangles(const BlockGrid& blocks, int blockRow,
                                                int blockColumn, unsigned kept) {
    const int s = blocks.size;
    const int r0 = blockRow * s, c0 = blockColumn * s;
    if (kept == 0) // the two triangles of a cell, s cells wide
        return {ChartTriangle{{{r0, c0}, {r0 + s, c0}, {r0, c0 + s}}},
                ChartTriangle{{{r0, c0 + s}, {r0 + s, c0}, {r0 + s, c0 + s}}}};
    // The outline, corner to corner: down the first column, along the last row, up the last
    // column, back along the first row; an edge that is kept has every vertex on it.
    std::vector<std::array<int, 2>> outline;
    const auto edge = [&](std::array<int, 2> from, std::array<int, 2> step, unsigned bit) {
        const int inner = (kept & bit) != 0 ? s : 1;
        for (int k = 0; k < s; k += s / inner)
            outline.push_back({from[0] + k * step[0], from[1] + k * step[1]});
    };
    edge({r0, c0}, {1, 0}, 1u);
    edge({r0 + s, c0}, {0, 1}, 2u);
    edge({r0 + s, c0 + s}, {-1, 0}, 4u);
    edge({r0, c0 + s}, {0, -1}, 8u);
    // The outline runs counter-clockwise in (row, column), as (r, c) (r + 1, c) (r, c + 1) does.
    const std::array<int, 2> centre{r0 + s / 2, c0 + s / 2};
    std::vector<ChartTriangle> fan;
    for (std::size_t k = 0; k < outline.size(); ++k)
        fan.push_back({centre, outline[k], outline[(k + 1) % outline.size()]});
    return fan;
}

Mesh coarseMesh(const Mesh& mesh, const GridCharts& charts, const BlockGrid& blocks,
                const CoarseBlocks& coarse) {
    std::vector<std::uint32_t> indices;
    indices.reserve(mesh.indices.size());
    const auto original = [&](std::int32_t t) {
        if (t < 0) return;
        const auto at = mesh.indices.begin() + 3 * static_cast<std::ptrdiff_t>(t);
        indices.insert(indices.end(), at, at + 3);
    };
    const int s = blocks.size;
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        const BlockGrid::Chart& b = blocks.charts[k];
        const auto isCoarse = [&](int r, int c) {
            const int br = r / s, bc = c / s;
            return br < b.rows && bc < b.columns &&
                   coarse[k][static_cast<std::size_t>(br * b.columns + bc)] != 0;
        };
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c) {
                if (!isCoarse(r, c)) {
                    for (std::int32_t t : charts.trianglesOf(k, r, c))
                        original(t);
                    continue;
                }
                if (r % s != 0 || c % s != 0) continue; // the block is drawn at its first cell
                const int br = r / s, bc = c / s;
                for (const ChartTriangle& t : coarseBlockTriangles(
                         blocks, br, bc, keptEdges(charts, blocks, coarse, k, br, bc)))
                    for (const auto& [row, column] : t)
                        indices.push_back(g.vertex(row, column));
            }
    }
    for (std::uint32_t t : charts.otherTriangles)
        original(static_cast<std::int32_t>(t));
    Mesh out = withOnlyUsedVertices(mesh, indices);
    out.grid.reset(); // no longer the builder's layout
    return out;
}

} // namespace shadelab
