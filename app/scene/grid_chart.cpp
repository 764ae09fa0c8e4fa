#include "scene/grid_chart.h"

#include <algorithm>
#include <array>

namespace shadelab {
namespace {

using Kind = AnalyticSurface::Kind;

// The charts and the vertex and triangle counts the builder gives for `layout`.
struct Expected {
    std::vector<GridChart> charts;
    std::size_t vertices = 0, triangles = 0;
};

std::optional<Expected> expectedLayout(const GridLayout& layout) {
    const auto n = [](int value) { return static_cast<std::uint32_t>(value); };
    const int u = layout.u, v = layout.v;
    Expected e;
    switch (layout.kind) {
    case Kind::Sphere: // u segments, v rings; the rings 1 .. v - 1 are the chart's rows
        if (u < 3 || v < 2) return std::nullopt;
        e.vertices = static_cast<std::size_t>((v - 1) * (u + 1) + 2 * u);
        e.triangles = static_cast<std::size_t>(2 * u * (v - 1));
        if (v >= 3) e.charts.push_back({v - 2, u, false, true, n(u), n(u + 1), 1});
        return e;
    case Kind::Torus: // u major (columns), v minor (rows)
        if (u < 3 || v < 3) return std::nullopt;
        e.vertices = static_cast<std::size_t>((u + 1) * (v + 1));
        e.triangles = static_cast<std::size_t>(2 * u * v);
        e.charts.push_back({v, u, true, true, 0, n(u + 1), 1});
        return e;
    case Kind::Plane:
        if (u < 1 || u != v) return std::nullopt;
        e.vertices = static_cast<std::size_t>((u + 1) * (u + 1));
        e.triangles = static_cast<std::size_t>(2 * u * u);
        e.charts.push_back({u, u, false, false, 0, n(u + 1), 1});
        return e;
    case Kind::Teapot: { // 32 patches; a patch's row is its v, its column its u
        if (u < 2 || u != v) return std::nullopt;
        const std::uint32_t side = n(u + 1);
        e.vertices = static_cast<std::size_t>(32) * side * side;
        e.triangles = static_cast<std::size_t>(64 * u * u - 8 * u);
        for (std::uint32_t p = 0; p < 32; ++p)
            e.charts.push_back({u, u, false, false, p * side * side, 1, side});
        return e;
    }
    }
    return std::nullopt;
}

struct Place {
    std::int32_t chart = -1;
    int r = 0, c = 0;
};

// The two triangles of cell (r, c), as the builders emit them.
std::array<std::array<std::uint32_t, 3>, 2> cellPattern(const GridChart& g, int r, int c) {
    return {{{g.vertex(r, c), g.vertex(r + 1, c), g.vertex(r, c + 1)},
             {g.vertex(r, c + 1), g.vertex(r + 1, c), g.vertex(r + 1, c + 1)}}};
}

} // namespace

std::optional<GridCharts> gridCharts(const Mesh& mesh) {
    if (!mesh.grid) return std::nullopt;
    const std::optional<Expected> expected = expectedLayout(*mesh.grid);
    if (!expected || mesh.positions.size() != expected->vertices ||
        mesh.triangleCount() != expected->triangles || mesh.normals.size() != mesh.positions.size())
        return std::nullopt;
    GridCharts out;
    out.charts = expected->charts;
    std::vector<Place> places(mesh.positions.size());
    for (std::size_t k = 0; k < out.charts.size(); ++k) {
        const GridChart& g = out.charts[k];
        out.cellTriangles.emplace_back(static_cast<std::size_t>(g.rows * g.columns),
                                       std::array<std::int32_t, 2>{-1, -1});
        for (int r = 0; r <= g.rows; ++r)
            for (int c = 0; c <= g.columns; ++c)
                places[g.vertex(r, c)] = {static_cast<std::int32_t>(k), r, c};
    }
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
        std::array<std::uint32_t, 3> v{mesh.indices[3 * t], mesh.indices[3 * t + 1],
                                       mesh.indices[3 * t + 2]};
        if (std::any_of(v.begin(), v.end(), [&](std::uint32_t i) { return i >= places.size(); }))
            return std::nullopt;
        const Place& p0 = places[v[0]];
        if (p0.chart < 0 || places[v[1]].chart != p0.chart || places[v[2]].chart != p0.chart) {
            out.otherTriangles.push_back(t);
            continue;
        }
        const GridChart& g = out.charts[static_cast<std::size_t>(p0.chart)];
        const int r = std::min({p0.r, places[v[1]].r, places[v[2]].r});
        const int c = std::min({p0.c, places[v[1]].c, places[v[2]].c});
        if (r >= g.rows || c >= g.columns) return std::nullopt;
        const auto pattern = cellPattern(g, r, c);
        const int half = v == pattern[0] ? 0 : v == pattern[1] ? 1 : -1;
        if (half < 0) return std::nullopt; // not the builder's cell
        out.cellTriangles[static_cast<std::size_t>(p0.chart)]
                         [static_cast<std::size_t>(r * g.columns + c)][half] =
            static_cast<std::int32_t>(t);
    }
    return out;
}

} // namespace shadelab
