#include "choice/chart_data.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "choice/candidate.h"
#include "choice/kept_per_mesh.h"
#include "choice/normal_angles.h"

namespace shadelab::choice {

MeshCharts meshChartsOf(const ChartData& data, const Mesh& mesh) {
    return {data.charts, mesh.positions, mesh.normals, data.cellTurn, data.otherSheet};
}

std::vector<Tiling> tilingOf(const GridCharts& charts, int size) {
    std::vector<Tiling> out;
    for (const GridChart& g : charts.charts)
        out.push_back({g.rows / size, g.columns / size});
    return out;
}

namespace {

// A block's fine vertices' bounding sphere, and the positions of those on its chart's border.
struct BlockSphere {
    std::size_t chart = 0;
    int br = 0, bc = 0;
    dvec3 centre{0.0};
    double radius = 0.0;
    std::vector<dvec3> border;
};

BlockSphere blockSphere(const MeshCharts& m, std::size_t chart, int br, int bc, int s) {
    const GridChart& g = m.charts.charts[chart];
    BlockSphere b{chart, br, bc, dvec3(0.0), 0.0, {}};
    const int r0 = br * s, c0 = bc * s;
    for (int r = r0; r <= r0 + s; ++r)
        for (int c = c0; c <= c0 + s; ++c) {
            b.centre += dvec3(m.position[g.vertex(r, c)]);
            if (r == 0 || c == 0 || r == g.rows || c == g.columns)
                b.border.push_back(dvec3(m.position[g.vertex(r, c)]));
        }
    b.centre /= static_cast<double>((s + 1) * (s + 1));
    for (int r = r0; r <= r0 + s; ++r)
        for (int c = c0; c <= c0 + s; ++c)
            b.radius =
                std::max(b.radius, glm::length(dvec3(m.position[g.vertex(r, c)]) - b.centre));
    return b;
}

// Two blocks of different charts that share a vertex position on their borders continue one
// sheet across a seam (the teapot's patches); any other block of another chart is another sheet.
bool shareSeam(const BlockSphere& a, const BlockSphere& b, double tolerance) {
    for (const dvec3& p : a.border)
        for (const dvec3& q : b.border)
            if (glm::length(p - q) <= tolerance) return true;
    return false;
}

// How near another sheet comes to each block (MeshCharts::otherSheet), through a grid of
// cells twice the largest block's radius: a block's spheres within a block's size are looked at.
std::vector<std::vector<double>> otherSheetDistances(const MeshCharts& m, int s) {
    const std::vector<Tiling> blocks = tilingOf(m.charts, s);
    std::vector<BlockSphere> all;
    double largest = 0.0;
    std::vector<std::vector<double>> out;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        out.emplace_back(static_cast<std::size_t>(blocks[k].rows * blocks[k].columns), kNoBound);
        for (int br = 0; br < blocks[k].rows; ++br)
            for (int bc = 0; bc < blocks[k].columns; ++bc) {
                all.push_back(blockSphere(m, k, br, bc, s));
                largest = std::max(largest, all.back().radius);
            }
    }
    if (!(largest > 0.0)) return out;
    const double cell = 3.0 * largest, cap = largest, tolerance = 1e-6 * largest;
    const auto cellOf = [&](const dvec3& p) { return glm::ivec3(glm::floor(p / cell)); };
    const auto key = [](const glm::ivec3& c) {
        return (static_cast<std::int64_t>(c.x) * 73856093) ^
               (static_cast<std::int64_t>(c.y) * 19349663) ^
               (static_cast<std::int64_t>(c.z) * 83492791);
    };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
    for (std::size_t i = 0; i < all.size(); ++i)
        grid[key(cellOf(all[i].centre))].push_back(i);
    for (BlockSphere& b : all) {
        const glm::ivec3 at = cellOf(b.centre);
        double nearest = kNoBound;
        for (int dx = -1; dx <= 1; ++dx) // centres within 3 x the largest radius
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto found = grid.find(key(at + glm::ivec3(dx, dy, dz)));
                    if (found == grid.end()) continue;
                    for (std::size_t j : found->second) {
                        const BlockSphere& o = all[j];
                        if (o.chart == b.chart) continue;
                        const double lower = glm::length(o.centre - b.centre) - b.radius - o.radius;
                        if (lower >= cap || lower >= nearest || shareSeam(b, o, tolerance))
                            continue;
                        nearest = std::max(0.0, lower);
                    }
                }
        out[b.chart][static_cast<std::size_t>(b.br * blocks[b.chart].columns + b.bc)] = nearest;
    }
    return out;
}

std::shared_ptr<const ChartData> buildChartData(const Mesh& mesh, GridCharts charts) {
    auto out = std::make_shared<ChartData>();
    out->charts = std::move(charts);
    out->vertices = mesh.positions.size();
    for (std::size_t k = 0; k < out->charts.charts.size(); ++k) {
        const GridChart& g = out->charts.charts[k];
        std::vector<double> turn(static_cast<std::size_t>(g.rows * g.columns), kNoBound);
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c) {
                if (!out->charts.whole(k, r, c)) continue;
                double rate = 0.0;
                for (std::int32_t t : out->charts.trianglesOf(k, r, c)) {
                    std::array<dvec3, 3> p, n;
                    for (int i = 0; i < 3; ++i) {
                        const std::uint32_t v = mesh.indices[3 * static_cast<std::size_t>(t) + i];
                        p[i] = dvec3(mesh.positions[v]);
                        n[i] = dvec3(mesh.normals[v]);
                    }
                    rate = std::max(rate, normalTurnRate(p, n));
                }
                turn[static_cast<std::size_t>(r * g.columns + c)] = rate;
            }
        out->cellTurn.push_back(std::move(turn));
    }
    if (out->charts.charts.size() > 1) {
        // The smallest blocks' distances, and a larger block's the least of its small ones' (its
        // region is theirs; a seam a small pair does not share only makes it nearer).
        const int smallest = kSimplifiedBlockSizes[0];
        out->otherSheet.push_back(otherSheetDistances(meshChartsOf(*out, mesh), smallest));
        for (std::size_t k = 1; k < std::size(kSimplifiedBlockSizes); ++k) {
            const int ratio = kSimplifiedBlockSizes[k] / smallest;
            std::vector<std::vector<double>> larger;
            for (std::size_t chart = 0; chart < out->charts.charts.size(); ++chart) {
                const GridChart& g = out->charts.charts[chart];
                const int rows = g.rows / kSimplifiedBlockSizes[k];
                const int columns = g.columns / kSimplifiedBlockSizes[k];
                const int smallColumns = g.columns / smallest;
                std::vector<double> d(static_cast<std::size_t>(rows * columns), kNoBound);
                for (int br = 0; br < rows; ++br)
                    for (int bc = 0; bc < columns; ++bc)
                        for (int r = br * ratio; r < (br + 1) * ratio; ++r)
                            for (int c = bc * ratio; c < (bc + 1) * ratio; ++c)
                                d[static_cast<std::size_t>(br * columns + bc)] =
                                    std::min(d[static_cast<std::size_t>(br * columns + bc)],
                                             out->otherSheet[0][chart][static_cast<std::size_t>(
                                                 r * smallColumns + c)]);
                larger.push_back(std::move(d));
            }
            out->otherSheet.push_back(std::move(larger));
        }
    }
    return out;
}

} // namespace

std::shared_ptr<const ChartData> chartData(const Mesh& mesh) {
    return keptPerMesh<ChartData>(mesh, [](const Mesh& m) -> std::shared_ptr<const ChartData> {
        std::optional<GridCharts> charts = gridCharts(m);
        if (!charts) return nullptr;
        return buildChartData(m, std::move(*charts));
    });
}

} // namespace shadelab::choice
