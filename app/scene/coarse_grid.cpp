#include "scene/coarse_grid.h"

namespace shadelab {

CoarseBlocks noCoarseBlocks(const GridCharts& charts) {
    CoarseBlocks coarse;
    for (const GridChart& g : charts.charts)
        coarse.emplace_back(static_cast<std::size_t>(g.rows * g.columns), std::uint8_t{0});
    return coarse;
}

bool blockFits(const GridCharts& charts, std::size_t chart, int r0, int c0, int size) {
    const GridChart& g = charts.charts[chart];
    if (r0 < 0 || c0 < 0 || r0 + size > g.rows || c0 + size > g.columns) return false;
    for (int r = r0; r < r0 + size; ++r)
        for (int c = c0; c < c0 + size; ++c)
            if (!charts.whole(chart, r, c)) return false;
    return true;
}

namespace {

// `visit(chart, g, r, c, cell)` for every cell of every chart, row by row.
template <typename Visit> void forEachCell(const GridCharts& charts, const Visit& visit) {
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c)
                visit(k, g, r, c, static_cast<std::size_t>(r * g.columns + c));
    }
}

// Per chart, per cell: whether a coarse block covers it.
std::vector<std::vector<char>> coveredCells(const GridCharts& charts, const CoarseBlocks& coarse) {
    std::vector<std::vector<char>> covered;
    for (const GridChart& g : charts.charts)
        covered.emplace_back(static_cast<std::size_t>(g.rows * g.columns), 0);
    forEachCell(charts, [&](std::size_t k, const GridChart& g, int r, int c, std::size_t cell) {
        if (const int s = coarse[k][cell]; s > 0)
            for (int rr = r; rr < r + s; ++rr)
                for (int cc = c; cc < c + s; ++cc)
                    covered[k][static_cast<std::size_t>(rr * g.columns + cc)] = 1;
    });
    return covered;
}

} // namespace

UsedVertices::UsedVertices(const GridCharts& charts, const CoarseBlocks& coarse) : charts_(charts) {
    std::size_t total = 0;
    for (const GridChart& g : charts.charts) {
        first_.push_back(total);
        total += static_cast<std::size_t>((g.rows + 1) * (g.columns + 1));
    }
    used_.assign(total, 0);
    const std::vector<std::vector<char>> covered = coveredCells(charts, coarse);
    forEachCell(charts, [&](std::size_t k, const GridChart&, int r, int c, std::size_t cell) {
        if (coarse[k][cell] > 0) useCorners(k, r, c, coarse[k][cell]);
        if (!covered[k][cell]) useCorners(k, r, c, 1);
    });
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        // Borders that do not wrap are locked: every vertex on them used.
        for (int r = 0; r <= g.rows; ++r)
            for (int c = 0; c <= g.columns; ++c) {
                const bool rowBorder = !g.wrapsRows && (r == 0 || r == g.rows);
                const bool columnBorder = !g.wrapsColumns && (c == 0 || c == g.columns);
                if (rowBorder || columnBorder) used_[index(k, r, c)] = 1;
            }
    }
}

std::size_t UsedVertices::index(std::size_t chart, int r, int c) const {
    const GridChart& g = charts_.charts[chart];
    if (g.wrapsRows && r == g.rows) r = 0; // the seam's two copies are one vertex here
    if (g.wrapsColumns && c == g.columns) c = 0;
    return first_[chart] + static_cast<std::size_t>(r * (g.columns + 1) + c);
}

void UsedVertices::useCorners(std::size_t chart, int r0, int c0, int size) {
    used_[index(chart, r0, c0)] = 1;
    used_[index(chart, r0 + size, c0)] = 1;
    used_[index(chart, r0, c0 + size)] = 1;
    used_[index(chart, r0 + size, c0 + size)] = 1;
}

bool UsedVertices::used(std::size_t chart, int r, int c) const {
    return used_[index(chart, r, c)] != 0;
}

std::vector<ChartVertex> blockOutline(const UsedVertices& used, std::size_t chart, int r0, int c0,
                                      int size) {
    std::vector<ChartVertex> outline;
    const auto edge = [&](ChartVertex from, ChartVertex step) {
        for (int k = 0; k < size; ++k) {
            const ChartVertex v{from[0] + k * step[0], from[1] + k * step[1]};
            if (k == 0 || used.used(chart, v[0], v[1])) outline.push_back(v);
        }
    };
    edge({r0, c0}, {1, 0});
    edge({r0 + size, c0}, {0, 1});
    edge({r0 + size, c0 + size}, {-1, 0});
    edge({r0, c0 + size}, {0, -1});
    return outline;
}

std::vector<ChartTriangle> coarseBlockTriangles(const std::vector<ChartVertex>& outline, int r0,
                                                int c0, int size) {
    const int s = size;
    if (outline.size() == 4) // the two triangles of a cell, s cells wide
        return {ChartTriangle{{{r0, c0}, {r0 + s, c0}, {r0, c0 + s}}},
                ChartTriangle{{{r0, c0 + s}, {r0 + s, c0}, {r0 + s, c0 + s}}}};
    // The outline runs counter-clockwise in (row, column), as (r, c) (r + 1, c) (r, c + 1) does.
    const ChartVertex centre{r0 + s / 2, c0 + s / 2};
    std::vector<ChartTriangle> fan;
    for (std::size_t k = 0; k < outline.size(); ++k)
        fan.push_back({centre, outline[k], outline[(k + 1) % outline.size()]});
    return fan;
}

Mesh coarseMesh(const Mesh& mesh, const GridCharts& charts, const CoarseBlocks& coarse) {
    std::vector<std::uint32_t> indices;
    indices.reserve(mesh.indices.size());
    const auto original = [&](std::int32_t t) {
        if (t < 0) return;
        const auto at = mesh.indices.begin() + 3 * static_cast<std::ptrdiff_t>(t);
        indices.insert(indices.end(), at, at + 3);
    };
    const UsedVertices used(charts, coarse);
    const std::vector<std::vector<char>> covered = coveredCells(charts, coarse);
    forEachCell(charts, [&](std::size_t k, const GridChart& g, int r, int c, std::size_t cell) {
        if (const int s = coarse[k][cell]; s > 0) {
            for (const ChartTriangle& t :
                 coarseBlockTriangles(blockOutline(used, k, r, c, s), r, c, s))
                for (const auto& [row, column] : t)
                    indices.push_back(g.vertex(row, column));
        } else if (!covered[k][cell]) {
            for (std::int32_t t : charts.trianglesOf(k, r, c))
                original(t);
        }
    });
    for (std::uint32_t t : charts.otherTriangles)
        original(static_cast<std::int32_t>(t));
    Mesh out = withOnlyUsedVertices(mesh, indices);
    out.grid.reset(); // no longer the builder's layout
    return out;
}

} // namespace shadelab
