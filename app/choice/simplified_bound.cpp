#include "choice/simplified_bound.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <string_view>
#include <unordered_map>

#include "scene/coarse_grid.h"

namespace shadelab::choice {
namespace {

constexpr double kInfinite = std::numeric_limits<double>::infinity();

double angleBetween(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The largest angle of many pairs, kept as 1 - cos (monotone in the angle, no arc tangent per
// pair) and turned into the angle once.
struct LargestAngle {
    double oneLessCosine = 0.0;
    void add(const dvec3& a, const dvec3& unit) { // `unit` of length 1
        const double length = glm::length(a);
        oneLessCosine =
            std::max(oneLessCosine, length > 0.0 ? 1.0 - glm::dot(a, unit) / length : 2.0);
    }
    double radians() const { return std::acos(std::clamp(1.0 - oneLessCosine, -1.0, 1.0)); }
};

// How far a direction to a point turns when the point moves by `moved`, seen from `distance`.
double turnOf(double moved, double distance) {
    if (!(distance > 0.0)) return kInfinite;
    return moved >= distance ? std::numbers::pi : std::asin(moved / distance);
}

// The shortest unit blend of `normals`: no blend of them is shorter than their least dot
// product with their normalised sum (|a| >= a . m for a unit m).
double shortestBlend(std::initializer_list<dvec3> normals) {
    dvec3 sum(0.0);
    for (const dvec3& n : normals)
        sum += n;
    const double length = glm::length(sum);
    if (!(length > 0.0)) return 0.0;
    double least = kInfinite;
    for (const dvec3& n : normals)
        least = std::min(least, glm::dot(n, sum / length));
    return least;
}

// How fast the unit normal interpolated on a triangle turns per unit length: the operator norm
// of the blend's Jacobian (the largest generalised eigenvalue of N^T N against E^T E) over the
// blend's shortest length.
double normalTurnRate(const std::array<dvec3, 3>& p, const std::array<dvec3, 3>& n) {
    const dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const dvec3 n1 = n[1] - n[0], n2 = n[2] - n[0];
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double h11 = glm::dot(n1, n1), h12 = glm::dot(n1, n2), h22 = glm::dot(n2, n2);
    const double a = g11 * g22 - g12 * g12;
    if (!(a > 1e-24 * g11 * g22)) return kInfinite; // a degenerate triangle
    const double b = h11 * g22 + h22 * g11 - 2.0 * h12 * g12;
    const double c = h11 * h22 - h12 * h12;
    const double largest = (b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c))) / (2.0 * a);
    const double shortest = shortestBlend({n[0], n[1], n[2]});
    return shortest > 0.0 ? std::sqrt(std::max(0.0, largest)) / shortest : kInfinite;
}

// What the bound needs of a mesh whatever the view, computed once per mesh (model space).
struct ChartData {
    GridCharts charts;
    std::size_t vertices = 0;
    std::vector<std::vector<double>> cellTurn; // per chart, per cell: its triangles' largest rate
    // Per block size (kSimplifiedBlockSizes), per chart, per block: how near another sheet of the
    // mesh comes (a lower bound; infinite where none is within a block's size). Empty for a
    // mesh of one chart.
    std::vector<std::vector<std::vector<double>>> otherSheet;
};

// The mesh and its chart data, for one prediction (the data is kept, the mesh is the caller's).
struct MeshCharts {
    const GridCharts& charts;
    const std::vector<vec3>& position; // model space
    const std::vector<vec3>& normal;
    const std::vector<std::vector<double>>& cellTurn;
    const std::vector<std::vector<std::vector<double>>>& otherSheet;
};

MeshCharts meshChartsOf(const ChartData& data, const Mesh& mesh) {
    return {data.charts, mesh.positions, mesh.normals, data.cellTurn, data.otherSheet};
}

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
// The whole blocks of `size` cells a side in each chart: rows and columns of them, from (0, 0).
struct Tiling {
    int rows = 0, columns = 0;
};
std::vector<Tiling> tilingOf(const GridCharts& charts, int size) {
    std::vector<Tiling> out;
    for (const GridChart& g : charts.charts)
        out.push_back({g.rows / size, g.columns / size});
    return out;
}

std::vector<std::vector<double>> otherSheetDistances(const MeshCharts& m, int s) {
    const std::vector<Tiling> blocks = tilingOf(m.charts, s);
    std::vector<BlockSphere> all;
    double largest = 0.0;
    std::vector<std::vector<double>> out;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        out.emplace_back(static_cast<std::size_t>(blocks[k].rows * blocks[k].columns), kInfinite);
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
        double nearest = kInfinite;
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
        std::vector<double> turn(static_cast<std::size_t>(g.rows * g.columns), kInfinite);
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
                std::vector<double> d(static_cast<std::size_t>(rows * columns), kInfinite);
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

// Computed once per mesh and kept for the next prediction (the viewer predicts again as the
// camera moves): the last few meshes, by their contents.
std::shared_ptr<const ChartData> chartData(const Mesh& mesh) {
    static std::mutex mutex;
    static std::deque<std::pair<std::size_t, std::shared_ptr<const ChartData>>> kept;
    const auto bytes = [](const auto& values) {
        return std::string_view(reinterpret_cast<const char*>(values.data()),
                                values.size() * sizeof(values[0]));
    };
    const std::size_t key = std::hash<std::string_view>{}(bytes(mesh.positions)) ^
                            (std::hash<std::string_view>{}(bytes(mesh.normals)) * 31) ^
                            (std::hash<std::string_view>{}(bytes(mesh.indices)) * 131);
    {
        const std::lock_guard lock(mutex);
        for (const auto& [k, charts] : kept)
            if (k == key && charts->vertices == mesh.positions.size()) return charts;
    }
    std::optional<GridCharts> charts = gridCharts(mesh);
    if (!charts) return nullptr;
    std::shared_ptr<const ChartData> built = buildChartData(mesh, std::move(*charts));
    const std::lock_guard lock(mutex);
    kept.emplace_front(key, built);
    if (kept.size() > 4) kept.pop_back();
    return built;
}

// A block's two surfaces compared at the same chart point, model space: the unit normals'
// largest angle phi0 and the surfaces' largest distance G.
struct BlockGap {
    bool valid = false;
    double phi0 = kInfinite, gap = kInfinite;
    // The part of the surfaces' gap across the normal m of the block's centre vertex, and how far
    // the block's normals turn from m.
    double across = kInfinite, spread = kInfinite;
};

using ChartPoint = dvec2; // (row, column)

// The points of the overlay of a block's coarse triangles on its cells where the differences
// peak: every fine vertex of the block, and where a fan edge crosses a fine edge (a row, a
// column or a diagonal r + c = k of the chart).
std::vector<ChartPoint> overlayPoints(const std::vector<ChartTriangle>& triangles, int r0, int c0,
                                      int s) {
    std::vector<ChartPoint> points;
    for (int r = r0; r <= r0 + s; ++r)
        for (int c = c0; c <= c0 + s; ++c)
            points.push_back(ChartPoint(r, c));
    if (triangles.size() <= 2) return points; // the corner triangles follow fine diagonals
    for (const ChartTriangle& t : triangles) {
        const ChartPoint from(t[0][0], t[0][1]), to(t[1][0], t[1][1]); // centre -> outline
        const auto crossings = [&](double a, double b) {
            if (a == b) return;
            for (double k = std::ceil(std::min(a, b)); k <= std::max(a, b); k += 1.0) {
                const double u = (k - a) / (b - a);
                if (u > 0.0 && u < 1.0) points.push_back(from + u * (to - from));
            }
        };
        crossings(from.x, to.x);
        crossings(from.y, to.y);
        crossings(from.x + from.y, to.x + to.y);
    }
    return points;
}

// The barycentrics of `q` in the chart triangle `t`, or none outside it.
std::optional<dvec3> inTriangle(const ChartTriangle& t, const ChartPoint& q) {
    const ChartPoint a(t[0][0], t[0][1]), b(t[1][0], t[1][1]), c(t[2][0], t[2][1]);
    const auto cross = [](const ChartPoint& u, const ChartPoint& v) {
        return u.x * v.y - u.y * v.x;
    };
    const double area = cross(b - a, c - a);
    const double wb = cross(q - a, c - a) / area, wc = cross(b - a, q - a) / area;
    const double wa = 1.0 - wb - wc;
    constexpr double e = -1e-9;
    if (wa < e || wb < e || wc < e) return std::nullopt;
    return dvec3(wa, wb, wc);
}

struct Blend {
    dvec3 position, normal;
};

// The fine mesh at chart point q of block (r0, c0, s): its cell's triangle there.
Blend fineAt(const MeshCharts& m, const GridChart& g, const ChartPoint& q, int r0, int c0, int s) {
    const int r = std::clamp(static_cast<int>(std::floor(q.x)), r0, r0 + s - 1);
    const int c = std::clamp(static_cast<int>(std::floor(q.y)), c0, c0 + s - 1);
    const double fr = q.x - r, fc = q.y - c;
    std::array<std::uint32_t, 3> v;
    dvec3 w;
    if (fr + fc <= 1.0) {
        v = {g.vertex(r, c), g.vertex(r + 1, c), g.vertex(r, c + 1)};
        w = dvec3(1.0 - fr - fc, fr, fc);
    } else {
        v = {g.vertex(r, c + 1), g.vertex(r + 1, c), g.vertex(r + 1, c + 1)};
        w = dvec3(1.0 - fr, 1.0 - fc, fr + fc - 1.0);
    }
    Blend b{dvec3(0.0), dvec3(0.0)};
    for (int i = 0; i < 3; ++i) {
        b.position += w[i] * dvec3(m.position[v[i]]);
        b.normal += w[i] * dvec3(m.normal[v[i]]);
    }
    return b;
}

BlockGap blockGap(const MeshCharts& m, std::size_t chart, int r0, int c0, int s,
                  const std::vector<ChartTriangle>& triangles) {
    const GridChart& g = m.charts.charts[chart];
    BlockGap out;
    const auto normalAt = [&](const std::array<int, 2>& rc) {
        return dvec3(m.normal[g.vertex(rc[0], rc[1])]);
    };
    double shortest = kInfinite;
    for (const ChartTriangle& t : triangles)
        shortest =
            std::min(shortest, shortestBlend({normalAt(t[0]), normalAt(t[1]), normalAt(t[2])}));
    if (!(shortest > 0.5)) return out;
    // m: the centre vertex's normal; every normal of either drawing lies within `spread` of it
    // (a blend of normals lies in their cone).
    const dvec3 centreNormal = glm::normalize(dvec3(m.normal[g.vertex(r0 + s / 2, c0 + s / 2)]));
    LargestAngle spreadAngle;
    for (int r = r0; r <= r0 + s; ++r)
        for (int c = c0; c <= c0 + s; ++c)
            spreadAngle.add(dvec3(m.normal[g.vertex(r, c)]), centreNormal);
    const double spread = spreadAngle.radians();
    LargestAngle angle;
    double gap = 0.0, across = 0.0;
    for (const ChartPoint& q : overlayPoints(triangles, r0, c0, s)) {
        std::optional<dvec3> w;
        const ChartTriangle* in = nullptr;
        for (const ChartTriangle& t : triangles)
            if ((w = inTriangle(t, q))) {
                in = &t;
                break;
            }
        if (!in) return out; // not inside the block's triangles: no bound
        Blend coarse{dvec3(0.0), dvec3(0.0)};
        for (int i = 0; i < 3; ++i) {
            const std::uint32_t v = g.vertex((*in)[i][0], (*in)[i][1]);
            coarse.position += (*w)[i] * dvec3(m.position[v]);
            coarse.normal += (*w)[i] * dvec3(m.normal[v]);
        }
        const Blend fine = fineAt(m, g, q, r0, c0, s);
        angle.add(coarse.normal, glm::normalize(fine.normal));
        const dvec3 d = fine.position - coarse.position;
        gap = std::max(gap, glm::length(d));
        across = std::max(across, glm::length(d - glm::dot(d, centreNormal) * centreNormal));
    }
    out.valid = true;
    // Between the overlay's vertices both unit normals move along arcs of at most 2 spread; the
    // normalised blend strays from an even pace along its arc by at most 0.016 of the arc cubed
    // (measured over arcs up to 0.6 radians), so (2 spread)^3 / 8 covers both with room.
    out.phi0 = angle.radians() + std::pow(2.0 * spread, 3.0) / 8.0;
    out.gap = gap;
    out.across = across;
    out.spread = spread;
    return out;
}

// The view: the mesh's vertices in eye space, which cells face the eye, the scale of the
// instance (a similarity), the lights.
struct View {
    const Frame& frame;
    std::vector<vec3> positionEye, normalEye; // per vertex (float: what the bound asks of them)
    std::vector<std::vector<char>> cellFront, cellBack; // per chart, per cell: all its triangles
    bool doubleSided = false;
    double scale = 1.0;
    bool mirrored = false;
    double steps = 0.0; // 255 x the largest texel
};

// Whether the instance's eyeFromModel is a rotation times a scale (angles kept, lengths scaled).
std::optional<double> similarityScale(const dmat4& eyeFromModel) {
    const dmat3 m(eyeFromModel);
    const dmat3 mtm = glm::transpose(m) * m;
    const double s2 = (mtm[0][0] + mtm[1][1] + mtm[2][2]) / 3.0;
    if (!(s2 > 0.0) || !std::isfinite(s2)) return std::nullopt;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::abs(mtm[i][j] - (i == j ? s2 : 0.0)) > 1e-9 * s2) return std::nullopt;
    return std::sqrt(s2);
}

// Whether cell (r, c) of the chart, or the cell a wrapping chart puts there, faces the eye; a
// cell past a border that does not wrap is not asked.
bool facesAt(const std::vector<std::vector<char>>& cells, const GridChart& g, std::size_t chart,
             int r, int c) {
    if (r < 0 || r >= g.rows) {
        if (!g.wrapsRows) return true;
        r = (r + g.rows) % g.rows;
    }
    if (c < 0 || c >= g.columns) {
        if (!g.wrapsColumns) return true;
        c = (c + g.columns) % g.columns;
    }
    return cells[chart][static_cast<std::size_t>(r * g.columns + c)] != 0;
}

// Whether every cell of the block and of the ring around it is in `cells` (front or back).
bool allAround(const std::vector<std::vector<char>>& cells, const GridChart& g, std::size_t chart,
               int r0, int c0, int s) {
    for (int r = r0 - 1; r <= r0 + s; ++r)
        for (int c = c0 - 1; c <= c0 + s; ++c)
            if (!facesAt(cells, g, chart, r, c)) return false;
    return true;
}

// A coarse triangle in eye space: its corners, and its normal towards its front (not unit).
struct EyeTriangle {
    std::array<dvec3, 3> corners;
    dvec3 face;
};

EyeTriangle eyeTriangle(const View& view, const GridChart& g, const ChartTriangle& t) {
    EyeTriangle e;
    for (int i = 0; i < 3; ++i)
        e.corners[i] = dvec3(view.positionEye[g.vertex(t[i][0], t[i][1])]);
    e.face = glm::cross(e.corners[1] - e.corners[0], e.corners[2] - e.corners[0]);
    if (view.mirrored) e.face = -e.face;
    return e;
}

// Whether every coarse triangle faces away from the eye (its plane's side, the same at every
// point of it): culled, as the block's cells are.
bool allFaceAway(const View& view, const GridChart& g, const std::vector<ChartTriangle>& tris) {
    for (const ChartTriangle& t : tris) {
        const EyeTriangle e = eyeTriangle(view, g, t);
        if (!(glm::dot(e.face, -e.corners[0]) < 0.0)) return false;
    }
    return true;
}

double turnAround(const MeshCharts& m, const GridChart& g, std::size_t chart, int r0, int c0,
                  int s) {
    double turn = 0.0;
    for (int r = r0 - 1; r <= r0 + s; ++r)
        for (int c = c0 - 1; c <= c0 + s; ++c) {
            int rr = r, cc = c;
            if (rr < 0 || rr >= g.rows) {
                if (!g.wrapsRows) continue;
                rr = (rr + g.rows) % g.rows;
            }
            if (cc < 0 || cc >= g.columns) {
                if (!g.wrapsColumns) continue;
                cc = (cc + g.columns) % g.columns;
            }
            turn = std::max(turn, m.cellTurn[chart][static_cast<std::size_t>(rr * g.columns + cc)]);
        }
    return turn;
}

// The coarse triangles in eye space: all facing the eye, and the least cosine of the angle
// between a ray to a corner and the triangle's normal (0 where one faces away).
double leastCosine(const View& view, const GridChart& g, const std::vector<ChartTriangle>& tris) {
    double least = 1.0;
    for (const ChartTriangle& t : tris) {
        const EyeTriangle e = eyeTriangle(view, g, t);
        const double length = glm::length(e.face);
        if (!(length > 0.0)) return 0.0;
        for (const dvec3& corner : e.corners)
            least = std::min(least, glm::dot(e.face / length, -glm::normalize(corner)));
    }
    return std::max(least, 0.0);
}

// A block's bound in steps, and how far a ray runs between its two surfaces (eye space).
// Why a block keeps its cells (SimplifiedBlocks counts them).
enum class Kept : char { No, Contour, Sheet, Budget };

struct BlockBound {
    double steps = kInfinite;
    double run = kInfinite;
    Kept why = Kept::Budget; // where steps is infinite
    bool culled = false;     // facing away in both drawings: nothing drawn, no depth written
    bool bounded = false;    // computed (a first bound is computed where it is asked for)
};

// The block's bound in steps, from its gaps and the view (the header's derivation).
double lightingBound(const MeshCharts& m, const View& view, std::size_t chart, int r0, int c0,
                     int s, const std::vector<ChartTriangle>& tris, const BlockGap& gap,
                     const PredictOptions& options, double& runOut, Kept& why, bool& culled) {
    why = Kept::Budget;
    if (!gap.valid) return kInfinite;
    const GridChart& g = m.charts.charts[chart];
    // Facing away in both drawings, cells and coarse triangles alike: culled, nothing drawn.
    if (!view.doubleSided && allAround(view.cellBack, g, chart, r0, c0, s) &&
        allFaceAway(view, g, tris)) {
        runOut = 0.0;
        culled = true;
        return 0.0;
    }
    // The negative control takes every ray head-on, blind to a contour inside the block and to
    // how far the silhouette moves.
    why = Kept::Contour;
    if (!options.ignoreContours && !allAround(view.cellFront, g, chart, r0, c0, s))
        return kInfinite;
    const double cosine = options.ignoreContours ? 1.0 : leastCosine(view, g, tris);
    if (!(cosine > 0.0)) return kInfinite;
    why = Kept::Budget;
    const double gapEye = gap.gap * view.scale;
    const double run = gapEye / cosine; // x_c to x_f along the ray
    runOut = run;
    const double turn = turnAround(m, g, chart, r0, c0, s) / view.scale;
    // How far along the mesh x_f lies from the mesh's point at q: the gap's part across m, the
    // rest of the gap tilted by at most the spread, and the ray's run across m (its sine to the
    // coarse triangle, plus the spread between that triangle and m).
    const double sine = std::sqrt(std::max(0.0, 1.0 - cosine * cosine));
    const double along = gap.across * view.scale + gap.spread * gapEye + run * (sine + gap.spread);
    const double phi = gap.phi0 + turn * along;
    if (!std::isfinite(phi)) return kInfinite;

    const std::uint32_t centreVertex = g.vertex(r0 + s / 2, c0 + s / 2);
    const dvec3 centre(view.positionEye[centreVertex]);
    const dvec3 n0(view.normalEye[centreVertex]);
    double radius = 0.0, spread = 0.0; // of the block's corners around its centre
    for (const ChartTriangle& t : tris)
        for (const auto& rc : t) {
            const std::uint32_t v = g.vertex(rc[0], rc[1]);
            radius = std::max(radius, glm::length(dvec3(view.positionEye[v]) - centre));
            spread = std::max(spread, angleBetween(dvec3(view.normalEye[v]), n0));
        }
    const double eyeDistance = glm::length(centre) - radius;
    const dvec3 v0 = -glm::normalize(centre);
    const double viewSpread = turnOf(radius, eyeDistance), viewMove = turnOf(run, eyeDistance);
    const double a = static_cast<double>(view.frame.shininess);
    double bound = 0.0;
    for (const LightEye& light : view.frame.lights) {
        if (light.spot) return kInfinite;
        dvec3 l0;
        double lightSpread = 0.0, lightMove = 0.0;
        if (light.position.w != 0.0f) {
            const dvec3 toLight = dvec3(light.position) / double(light.position.w) - centre;
            const double distance = glm::length(toLight) - radius;
            l0 = glm::normalize(toLight);
            lightSpread = turnOf(radius, distance);
            lightMove = turnOf(run, distance);
        } else {
            l0 = glm::normalize(dvec3(light.position));
        }
        const double kd = std::max({light.diffuse.x, light.diffuse.y, light.diffuse.z});
        const double ks = std::max({light.specular.x, light.specular.y, light.specular.z});
        // N.L over both drawings: N within spread + phi of n0, L within lightSpread of l0.
        const double nl = angleBetween(n0, l0);
        const double nlTurn = spread + phi + lightSpread + lightMove;
        if (nl - nlTurn < 0.5 * std::numbers::pi) bound += kd * (phi + lightMove);
        if (ks <= 0.0) continue;
        if (a < 1.0) return kInfinite;
        const dvec3 r0v = 2.0 * glm::dot(n0, l0) * n0 - l0;
        const double rv = angleBetween(r0v, v0);
        const double rvTurn =
            2.0 * (spread + phi) + lightSpread + lightMove + viewSpread + viewMove;
        const double tHigh =
            rv - rvTurn >= 0.5 * std::numbers::pi ? 0.0 : std::cos(std::max(0.0, rv - rvTurn));
        bound += ks * a * std::pow(tHigh, a - 1.0) * (2.0 * phi + lightMove + viewMove);
        // The guard cuts the highlight off where N.L changes sign inside the block: a step.
        if (view.frame.specularGuard && nl + nlTurn > 0.5 * std::numbers::pi &&
            nl - nlTurn < 0.5 * std::numbers::pi)
            bound += ks * std::pow(tHigh, a);
    }
    return view.steps * bound;
}

// A block's bound drawn as `outline` says (its corners alone, or a fan onto more of them).
BlockBound blockBound(const MeshCharts& m, const View& view, std::size_t chart, int r0, int c0,
                      int s, const std::vector<ChartVertex>& outline,
                      const PredictOptions& options) {
    BlockBound b;
    const std::vector<ChartTriangle> tris = coarseBlockTriangles(outline, r0, c0, s);
    b.steps = lightingBound(m, view, chart, r0, c0, s, tris, blockGap(m, chart, r0, c0, s, tris),
                            options, b.run, b.why, b.culled);
    return b;
}

// The outline of a block drawn as its corners alone.
std::vector<ChartVertex> cornersOf(int r0, int c0, int s) {
    return {{r0, c0}, {r0 + s, c0}, {r0 + s, c0 + s}, {r0, c0 + s}};
}

View makeView(const MeshCharts& m, const Scene& scene, const Mesh& mesh, const Instance& instance,
              const Frame& frame, double scale, int threads) {
    View view{frame, {}, {}, {}, {}, scene.materialOf(mesh).doubleSided, scale, false, 0.0};
    const InstanceMatrices mats = instanceMatrices(frame, instance);
    view.mirrored = mats.mirrored;
    const std::size_t n = m.position.size();
    view.positionEye.resize(n);
    view.normalEye.resize(n);
    // Each vertex in eye space and in the window (w <= 0: behind the eye), once.
    std::vector<vec2> window(n);
    std::vector<char> inFront(n);
    inHalves(n, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const dvec3 positionEye(mats.eyeFromModel * dvec4(dvec3(m.position[v]), 1.0));
            view.positionEye[v] = vec3(positionEye);
            const dvec3 normal = mats.normalEyeFromModel * dvec3(m.normal[v]);
            view.normalEye[v] = vec3(glm::length(normal) > 0.0 ? glm::normalize(normal) : normal);
            const dvec4 clip = frame.clipFromEye * dvec4(positionEye, 1.0);
            inFront[v] = clip.w > 0.0;
            window[v] = vec2(dvec2((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                                   (clip.y / clip.w + 1.0) * 0.5 * frame.height));
        }
    });
    // How each triangle faces the eye, as windowFacing says: 1 front, 0 back, 2 edge-on or
    // crossing the eye plane.
    std::vector<char> facing(mesh.triangleCount(), 2);
    inHalves(facing.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
            const std::uint32_t* v = &mesh.indices[3 * t];
            if (!inFront[v[0]] || !inFront[v[1]] || !inFront[v[2]]) continue;
            const dvec2 a(window[v[0]]), b(window[v[1]]), c(window[v[2]]);
            double twice = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
            if (view.mirrored) twice = -twice;
            facing[t] = twice > 0.0 ? 1 : twice < 0.0 ? 0 : 2;
        }
    });
    for (std::size_t k = 0; k < m.charts.charts.size(); ++k) {
        const GridChart& g = m.charts.charts[k];
        std::vector<char> front(static_cast<std::size_t>(g.rows * g.columns), 0);
        std::vector<char> back(front.size(), 0);
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c) {
                const auto all = [&](char side) {
                    bool every = m.charts.whole(k, r, c);
                    for (std::int32_t t : m.charts.trianglesOf(k, r, c))
                        every = every && t >= 0 && facing[static_cast<std::size_t>(t)] == side;
                    return every;
                };
                front[static_cast<std::size_t>(r * g.columns + c)] = all(1);
                back[static_cast<std::size_t>(r * g.columns + c)] = all(0);
            }
        view.cellFront.push_back(std::move(front));
        view.cellBack.push_back(std::move(back));
    }
    view.steps = 255.0 * largestTexel(scene, mesh);
    return view;
}

// The blocks drawn coarse, of every size at once (docs/auto.md "Fewer triangles"):
// 1. every aligned block of every size bounded with its corners alone;
// 2. from the largest size down, each block within budget, farther from another sheet of the
//    mesh than the rays' runs can cross (so no depth order changes), and not inside a larger
//    coarse block, is coarse;
// 3. each coarse block whose outline gains vertices of its finer neighbours is bounded again
//    as its fan; one that misses is made finer (its four quarters where they qualify, else its
//    cells), and its neighbours are checked again, until none misses.
struct BlockChoice {
    const MeshCharts& m;
    const View& view;
    double within;
    const PredictOptions& options;
    // Per size (kSimplifiedBlockSizes), per chart, per aligned block: its first bound.
    std::vector<std::vector<std::vector<BlockBound>>> first;
    double longestRun = 0.0; // of the blocks within budget with another sheet near

    static std::size_t sizeIndexOf(int size) {
        std::size_t i = 0;
        while (kSimplifiedBlockSizes[i] != size)
            ++i;
        return i;
    }
    std::size_t blockIndex(std::size_t chart, int r0, int c0, int size) const {
        const int columns = m.charts.charts[chart].columns / size;
        return static_cast<std::size_t>((r0 / size) * columns + c0 / size);
    }
    double sheetDistance(std::size_t chart, int r0, int c0, int size) const {
        return m.otherSheet.empty()
                   ? kInfinite
                   : m.otherSheet[sizeIndexOf(size)][chart][blockIndex(chart, r0, c0, size)];
    }
    // Whether a block bounded as `b` may be coarse (Kept::No): within budget, and where another
    // sheet is near, its ray's run no longer than the longest counted (longestRun) and that
    // sheet farther than both runs.
    Kept allows(const BlockBound& b, std::size_t chart, int r0, int c0, int size) const {
        if (b.culled) return Kept::No; // draws nothing in either drawing: no sheet to cross
        if (!(b.steps < within)) return std::isfinite(b.steps) ? Kept::Budget : b.why;
        const double sheet = sheetDistance(chart, r0, c0, size);
        if (options.ignoreContours || !std::isfinite(sheet)) return Kept::No;
        return b.run <= longestRun && sheet > b.run + longestRun ? Kept::No : Kept::Sheet;
    }
    const BlockBound& firstBound(std::size_t chart, int r0, int c0, int size) const {
        return first[sizeIndexOf(size)][chart][blockIndex(chart, r0, c0, size)];
    }
};

// The first bounds (corners alone) of the listed blocks of `size` not bounded yet, on two
// threads; a block that does not fit (past the chart, or a cell left out) stays infinite.
struct BlockAt {
    std::size_t chart;
    int r0, c0;
};
void boundBlocks(BlockChoice& choice, int size, const std::vector<BlockAt>& blocks) {
    std::vector<std::vector<BlockBound>>& bounds = choice.first[BlockChoice::sizeIndexOf(size)];
    inHalves(blocks.size(), choice.options.threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const auto [k, r0, c0] = blocks[i];
            BlockBound& b = bounds[k][choice.blockIndex(k, r0, c0, size)];
            if (b.bounded) continue;
            if (blockFits(choice.m.charts, k, r0, c0, size))
                b = blockBound(choice.m, choice.view, k, r0, c0, size, cornersOf(r0, c0, size),
                               choice.options);
            b.bounded = true;
        }
    });
}

const BlockBound& ensureFirst(BlockChoice& choice, std::size_t chart, int r0, int c0, int size) {
    boundBlocks(choice, size, {{chart, r0, c0}});
    return choice.firstBound(chart, r0, c0, size);
}

// Step 1: room for every aligned block's first bound, computed where it is asked for; those near
// another sheet at once, for the longest run any of them may have (BlockChoice::longestRun).
void firstBounds(BlockChoice& choice) {
    const GridCharts& charts = choice.m.charts;
    for (const int size : kSimplifiedBlockSizes) {
        std::vector<std::vector<BlockBound>> perChart;
        std::vector<BlockAt> nearSheets;
        for (std::size_t k = 0; k < charts.charts.size(); ++k) {
            const Tiling t = tilingOf(charts, size)[k];
            perChart.emplace_back(static_cast<std::size_t>(t.rows * t.columns));
            for (int r0 = 0; r0 < t.rows * size; r0 += size)
                for (int c0 = 0; c0 < t.columns * size; c0 += size)
                    if (std::isfinite(choice.sheetDistance(k, r0, c0, size)))
                        nearSheets.push_back({k, r0, c0});
        }
        choice.first.push_back(std::move(perChart));
        boundBlocks(choice, size, nearSheets);
        for (const auto& [k, r0, c0] : nearSheets) {
            const BlockBound& b = choice.firstBound(k, r0, c0, size);
            if (b.steps < choice.within && std::isfinite(b.run))
                choice.longestRun = std::max(choice.longestRun, b.run);
        }
    }
}

// The drawing being chosen: its blocks, which block covers each cell, the vertices it uses.
struct Layout {
    CoarseBlocks coarse;
    std::vector<std::vector<std::int32_t>> owner; // per chart, per cell: its block's first cell
    std::vector<std::vector<double>> bound;       // per chart, per first cell: the block's bound

    void place(const GridChart& g, std::size_t chart, int r0, int c0, int size, double steps) {
        const std::size_t origin = static_cast<std::size_t>(r0 * g.columns + c0);
        coarse[chart][origin] = static_cast<std::uint8_t>(size);
        bound[chart][origin] = steps;
        for (int r = r0; r < r0 + size; ++r)
            for (int c = c0; c < c0 + size; ++c)
                owner[chart][static_cast<std::size_t>(r * g.columns + c)] =
                    static_cast<std::int32_t>(origin);
    }
    void clear(const GridChart& g, std::size_t chart, int r0, int c0, int size) {
        coarse[chart][static_cast<std::size_t>(r0 * g.columns + c0)] = 0;
        for (int r = r0; r < r0 + size; ++r)
            for (int c = c0; c < c0 + size; ++c)
                owner[chart][static_cast<std::size_t>(r * g.columns + c)] = -1;
    }
};

// Step 2: the largest blocks first, each where its first bound allows and no coarse block
// covers it yet.
Layout placeBlocks(BlockChoice& choice) {
    const GridCharts& charts = choice.m.charts;
    Layout layout{noCoarseBlocks(charts), {}, {}};
    for (const GridChart& g : charts.charts) {
        layout.owner.emplace_back(static_cast<std::size_t>(g.rows * g.columns), -1);
        layout.bound.emplace_back(static_cast<std::size_t>(g.rows * g.columns), 0.0);
    }
    for (std::size_t i = std::size(kSimplifiedBlockSizes); i-- > 0;) {
        const int size = kSimplifiedBlockSizes[i];
        std::vector<BlockAt> open; // not inside a larger coarse block
        for (std::size_t k = 0; k < charts.charts.size(); ++k) {
            const GridChart& g = charts.charts[k];
            for (int r0 = 0; r0 + size <= g.rows; r0 += size)
                for (int c0 = 0; c0 + size <= g.columns; c0 += size)
                    if (layout.owner[k][static_cast<std::size_t>(r0 * g.columns + c0)] < 0)
                        open.push_back({k, r0, c0});
        }
        boundBlocks(choice, size, open);
        for (const auto& [k, r0, c0] : open) {
            const BlockBound& b = choice.firstBound(k, r0, c0, size);
            if (choice.allows(b, k, r0, c0, size) == Kept::No)
                layout.place(charts.charts[k], k, r0, c0, size, b.steps);
        }
    }
    return layout;
}

struct Pending {
    std::size_t chart;
    int r0, c0, size;
};

// The coarse blocks that touch the block at (r0, c0) of `size` across an edge or a corner.
void pushNeighbours(const Layout& layout, const GridChart& g, std::size_t chart, int r0, int c0,
                    int size, std::deque<Pending>& pending) {
    const auto at = [&](int r, int c) {
        if (r < 0 || r >= g.rows) {
            if (!g.wrapsRows) return;
            r = (r + g.rows) % g.rows;
        }
        if (c < 0 || c >= g.columns) {
            if (!g.wrapsColumns) return;
            c = (c + g.columns) % g.columns;
        }
        const std::int32_t origin =
            layout.owner[chart][static_cast<std::size_t>(r * g.columns + c)];
        if (origin < 0) return;
        const int size0 = layout.coarse[chart][static_cast<std::size_t>(origin)];
        if (size0 > 0) pending.push_back({chart, origin / g.columns, origin % g.columns, size0});
    };
    for (int k = -1; k <= size; ++k) {
        at(r0 - 1, c0 + k);
        at(r0 + size, c0 + k);
        at(r0 + k, c0 - 1);
        at(r0 + k, c0 + size);
    }
}

// Step 3: a block whose outline has gained vertices is bounded as its fan; one that misses is
// made finer, its neighbours checked again. Returns why each cell left fine was kept.
void stitchBlocks(BlockChoice& choice, Layout& layout) {
    const GridCharts& charts = choice.m.charts;
    UsedVertices used(charts, layout.coarse);
    std::deque<Pending> pending;
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c)
                if (const int size = layout.coarse[k][static_cast<std::size_t>(r * g.columns + c)])
                    pending.push_back({k, r, c, size});
    }
    while (!pending.empty()) {
        const auto [k, r0, c0, size] = pending.front();
        pending.pop_front();
        const GridChart& g = charts.charts[k];
        if (layout.coarse[k][static_cast<std::size_t>(r0 * g.columns + c0)] != size) continue;
        const std::vector<ChartVertex> outline = blockOutline(used, k, r0, c0, size);
        if (outline.size() == 4) continue; // its corners alone: its first bound holds
        const BlockBound b =
            blockBound(choice.m, choice.view, k, r0, c0, size, outline, choice.options);
        if (choice.allows(b, k, r0, c0, size) == Kept::No) {
            layout.bound[k][static_cast<std::size_t>(r0 * g.columns + c0)] = b.steps;
            continue;
        }
        // Finer: each quarter where its first bound allows it, else its cells.
        layout.clear(g, k, r0, c0, size);
        const int half = size / 2;
        for (int dr = 0; dr < size; dr += half)
            for (int dc = 0; dc < size; dc += half) {
                const int r = r0 + dr, c = c0 + dc;
                const bool quarter =
                    half >= kSimplifiedBlockSizes[0] &&
                    choice.allows(ensureFirst(choice, k, r, c, half), k, r, c, half) == Kept::No;
                if (quarter) {
                    layout.place(g, k, r, c, half, choice.firstBound(k, r, c, half).steps);
                    used.useCorners(k, r, c, half);
                    pending.push_back({k, r, c, half});
                } else {
                    for (int rr = r; rr < r + half; ++rr)
                        for (int cc = c; cc < c + half; ++cc)
                            used.useCorners(k, rr, cc, 1);
                }
            }
        pushNeighbours(layout, g, k, r0, c0, size, pending);
    }
}

// What the chosen blocks are: how many of each size, the cells they cover, and why each other
// cell keeps its own triangles (the reason its 2 x 2 block was refused; past the last whole block,
// or a cell left out: over budget).
SimplifiedBlocks describeBlocks(BlockChoice& choice, const Layout& layout, double& bound) {
    const GridCharts& charts = choice.m.charts;
    SimplifiedBlocks out;
    bound = 0.0;
    const int smallest = kSimplifiedBlockSizes[0];
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c) {
                const std::size_t cell = static_cast<std::size_t>(r * g.columns + c);
                ++out.cells;
                if (const int size = layout.coarse[k][cell]) {
                    ++out.coarse[choice.sizeIndexOf(size)];
                    out.largest = std::max(out.largest, size);
                    bound = std::max(bound, layout.bound[k][cell]);
                }
                if (layout.owner[k][cell] >= 0) {
                    ++out.cellsCoarse;
                    continue;
                }
                const int r0 = r / smallest * smallest, c0 = c / smallest * smallest;
                Kept why = Kept::Budget;
                if (blockFits(charts, k, r0, c0, smallest))
                    why = choice.allows(ensureFirst(choice, k, r0, c0, smallest), k, r0, c0,
                                        smallest);
                if (why == Kept::Contour)
                    ++out.atContours;
                else if (why == Kept::Sheet)
                    ++out.nearSheets;
                else
                    ++out.overBudget; // refused, or refused only once stitched
            }
    }
    return out;
}

} // namespace

bool maySimplify(const Scene& scene, std::size_t instanceIndex, const Frame& frame) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    const Material& material = scene.materialOf(mesh);
    return mesh.grid && frame.normals == NormalSource::File && material.baseColorTexture < 0 &&
           mesh.colors.empty() &&
           similarityScale(instanceMatrices(frame, instance).eyeFromModel).has_value();
}

std::vector<Candidate> simplifiedCandidates(const Scene& scene, std::size_t instanceIndex,
                                            const Frame& frame, double within,
                                            const PrimitiveCost& cost,
                                            const PredictOptions& options) {
    if (!maySimplify(scene, instanceIndex, frame)) return {};
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    const Material& material = scene.materialOf(mesh);
    const std::optional<double> scale =
        similarityScale(instanceMatrices(frame, instance).eyeFromModel);
    const std::shared_ptr<const ChartData> data = chartData(mesh);
    if (!data) return {};
    const MeshCharts mc = meshChartsOf(*data, mesh);
    const MeshCharts* charts = &mc;
    const View view = makeView(*charts, scene, mesh, instance, frame, *scale, options.threads);
    BlockChoice choice{*charts, view, within, options, {}, 0.0};
    firstBounds(choice);
    Layout layout = placeBlocks(choice);
    stitchBlocks(choice, layout);
    Candidate c;
    c.blocks = describeBlocks(choice, layout, c.bound);
    if (c.blocks.cellsCoarse == 0) return {};
    c.drawing.mode = ShadingMode::Phong;
    c.drawing.simplified =
        std::make_shared<const Mesh>(coarseMesh(mesh, charts->charts, layout.coarse));
    c.drawing.blockSize = c.blocks.largest;
    c.triangles = c.drawing.simplified->triangleCount();
    c.largest = -1;
    c.withinBudget = true;
    c.costMs = cost.ms(ShadingMode::Phong, meshWork(*c.drawing.simplified, instance, frame,
                                                    material.doubleSided, ShadingMode::Phong));
    std::vector<Candidate> out;
    out.push_back(std::move(c));
    return out;
}

} // namespace shadelab::choice
