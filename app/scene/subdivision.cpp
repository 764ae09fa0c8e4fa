#include "scene/subdivision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>

#include "core/error.h"
#include "scene/normals.h"

namespace shadelab {
namespace {

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t{a} << 32) | b;
}

// An output vertex on an edge: the edge's two vertices (in canonical order) and the cut.
struct CutKey {
    std::uint32_t lo, hi;
    int cut;
    bool operator==(const CutKey&) const = default;
};
struct CutKeyHash {
    std::size_t operator()(const CutKey& k) const {
        return (std::size_t{k.lo} * 73856093u) ^ (std::size_t{k.hi} * 19349663u) ^
               (static_cast<std::size_t>(k.cut) * 83492791u);
    }
};

// Positions that are one point up to float rounding get one number, in order of first
// appearance, and the first vertex of each number is its representative. "Up to rounding":
// within 2^-20 of the mesh's extent on every axis (a UV sphere's seam, u = 0 and u = 1, differs in
// the last bits of cos and sin). Edges are matched by these numbers, and a cut point is computed
// from the representatives' positions, so both sides of such a seam put the same bits on it.
struct Welded {
    std::vector<std::uint32_t> number;         // per vertex
    std::vector<std::uint32_t> representative; // per number
};

// Two positions are one within 2^-20 of the finite positions' extent on every axis; `lowest`
// gets the low corner of their box.
double weldTolerance(const std::vector<vec3>& positions, vec3& lowest) {
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const vec3& p : positions)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    const double extent = positions.empty() || lo.x > hi.x
                              ? 0.0
                              : double(std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}));
    lowest = lo;
    return std::ldexp(extent, -20);
}

// A point, or nothing finite: bit-equal positions only.
Welded weldEqualPositions(const std::vector<vec3>& positions) {
    Welded w;
    w.number = weldPositions(positions);
    for (std::size_t i = 0; i < positions.size(); ++i)
        if (w.number[i] == w.representative.size())
            w.representative.push_back(static_cast<std::uint32_t>(i));
    return w;
}

// A grid of cells one tolerance wide: a near position is in the same or a neighbouring cell.
class NearGrid {
public:
    using Cell = std::array<std::int64_t, 3>;

    NearGrid(const dvec3& origin, double tolerance) : origin_(origin), tolerance_(tolerance) {}

    Cell cellOf(const dvec3& p) const {
        const dvec3 q = (p - origin_) / tolerance_; // at most 2^20 per axis
        return {static_cast<std::int64_t>(std::floor(q.x)),
                static_cast<std::int64_t>(std::floor(q.y)),
                static_cast<std::int64_t>(std::floor(q.z))};
    }

    // The first number, in the cell of p and its neighbours, whose representative is within
    // the tolerance of p.
    std::optional<std::uint32_t> find(const dvec3& p, const Cell& cell,
                                      const std::vector<vec3>& positions,
                                      const std::vector<std::uint32_t>& representative) const {
        std::optional<std::uint32_t> found;
        for (int dz = -1; dz <= 1 && !found; ++dz)
            for (int dy = -1; dy <= 1 && !found; ++dy)
                for (int dx = -1; dx <= 1 && !found; ++dx) {
                    const auto it = cells_.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
                    if (it == cells_.end()) continue;
                    for (std::uint32_t number : it->second) {
                        const dvec3 d = glm::abs(dvec3(positions[representative[number]]) - p);
                        if (d.x <= tolerance_ && d.y <= tolerance_ && d.z <= tolerance_) {
                            found = number;
                            break;
                        }
                    }
                }
        return found;
    }

    void add(const Cell& cell, std::uint32_t number) { cells_[cell].push_back(number); }

private:
    struct CellHash {
        std::size_t operator()(const Cell& c) const {
            return static_cast<std::size_t>(c[0] * 73856093 ^ c[1] * 19349663 ^ c[2] * 83492791);
        }
    };
    dvec3 origin_;
    double tolerance_;
    std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> cells_; // -> numbers
};

Welded weldNearPositions(const std::vector<vec3>& positions) {
    vec3 lo;
    const double tolerance = weldTolerance(positions, lo);
    if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return weldEqualPositions(positions);
    Welded w;
    w.number.resize(positions.size());
    NearGrid grid{dvec3(lo), tolerance};
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const dvec3 p(positions[i]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            w.number[i] = static_cast<std::uint32_t>(w.representative.size());
            w.representative.push_back(static_cast<std::uint32_t>(i));
            continue;
        }
        const NearGrid::Cell cell = grid.cellOf(p);
        std::optional<std::uint32_t> found = grid.find(p, cell, positions, w.representative);
        if (!found) {
            found = static_cast<std::uint32_t>(w.representative.size());
            w.representative.push_back(static_cast<std::uint32_t>(i));
            grid.add(cell, *found);
        }
        w.number[i] = *found;
    }
    return w;
}

class Builder {
public:
    Builder(const Mesh& mesh, const dmat3& eyeNormalFromModel, bool textured)
        : in_(mesh), textured_(textured) {
        out_.name = mesh.name;
        out_.material = mesh.material;
        out_.normalsAsInterpolated = true;
        normalEye_ = eyeNormalFromModel;
        const double det = glm::determinant(eyeNormalFromModel);
        // A singular normal matrix belongs to an instance scaled to nothing: it covers no pixel.
        modelFromNormalEye_ =
            std::isfinite(det) && det != 0.0 ? glm::inverse(eyeNormalFromModel) : dmat3(0.0);
        for (int set = 0; set < 2; ++set)
            hasTexcoords_[set] = !mesh.texcoords[set].empty();
        hasColors_ = !mesh.colors.empty();
        welded_ = weldNearPositions(mesh.positions);
    }

    std::uint32_t welded(std::uint32_t vertex) const { return welded_.number[vertex]; }

    // Two vertices at one position draw alike: the same normal direction (in eye space, as the
    // shaders normalise it), texture coordinates and colour, to float rounding.
    bool sameAttributes(std::uint32_t a, std::uint32_t b) const {
        if (a == b) return true;
        const auto near = [](double x, double y) {
            return std::abs(x - y) <= 1e-5 * std::max({1.0, std::abs(x), std::abs(y)});
        };
        const dvec3 na = normalEye(a), nb = normalEye(b);
        for (int i = 0; i < 3; ++i)
            if (!near(na[i], nb[i])) return false;
        for (int set = 0; set < 2; ++set)
            if (hasTexcoords_[set] && textured_)
                for (int i = 0; i < 2; ++i)
                    if (!near(in_.texcoords[set][a][i], in_.texcoords[set][b][i])) return false;
        if (hasColors_)
            for (int i = 0; i < 4; ++i)
                if (!near(in_.colors[a][i], in_.colors[b][i])) return false;
        return true;
    }

    // The output vertex of an original vertex.
    std::uint32_t corner(std::uint32_t vertex) {
        const auto [it, added] = corners_.try_emplace(vertex, 0u);
        if (added)
            it->second =
                addVertex(dvec3(in_.positions[vertex]), {vertex, vertex, vertex}, {1.0, 0.0, 0.0});
        return it->second;
    }

    // Cut `cut` of `cuts` along the edge from original vertex u to v.
    std::uint32_t onEdge(std::uint32_t u, std::uint32_t v, int cut, int cuts) {
        if (cut == 0) return corner(u);
        if (cut == cuts) return corner(v);
        // One order for both triangles of the edge, by position, so that they compute the same
        // bits for the same point: seam duplicates (other vertices, same position) agree too.
        if (welded(u) > welded(v) || (welded(u) == welded(v) && u > v)) {
            std::swap(u, v);
            cut = cuts - cut;
        }
        const CutKey key{u, v, cut};
        const auto [it, added] = cuts_.try_emplace(key, 0u);
        if (added) {
            const double t = static_cast<double>(cut) / cuts;
            const dvec3 lo(in_.positions[welded_.representative[welded(u)]]);
            const dvec3 hi(in_.positions[welded_.representative[welded(v)]]);
            it->second = addVertex(lo + (hi - lo) * t, {u, v, v}, {1.0 - t, t, 0.0});
        }
        return it->second;
    }

    std::uint32_t inside(const std::uint32_t corners[3], const dvec3& weights) {
        const dvec3 position = dvec3(in_.positions[corners[0]]) * weights[0] +
                               dvec3(in_.positions[corners[1]]) * weights[1] +
                               dvec3(in_.positions[corners[2]]) * weights[2];
        return addVertex(position, {corners[0], corners[1], corners[2]}, weights);
    }

    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t parent) {
        if (a == b || b == c || c == a) return; // collapsed onto a coarser edge: covers nothing
        out_.indices.insert(out_.indices.end(), {a, b, c});
        parents_.push_back(parent);
    }

    Subdivided finish() { return {std::move(out_), std::move(parents_)}; }

private:
    // Phong's normal at a corner: normalised in eye space (phong.vert), zero where it has no
    // direction (the lighting leaves such a point ambient, as for a zero normal in a file).
    dvec3 normalEye(std::uint32_t vertex) const {
        const dvec3 n = normalEye_ * dvec3(in_.normals[vertex]);
        const double length = glm::length(n);
        return length > 0.0 && std::isfinite(length) ? n / length : dvec3(0.0);
    }

    std::uint32_t addVertex(const dvec3& position, std::array<std::uint32_t, 3> from,
                            const dvec3& w) {
        out_.positions.push_back(vec3(position));
        const dvec3 blended =
            normalEye(from[0]) * w[0] + normalEye(from[1]) * w[1] + normalEye(from[2]) * w[2];
        out_.normals.push_back(vec3(modelFromNormalEye_ * blended));
        for (int set = 0; set < 2; ++set)
            if (hasTexcoords_[set]) {
                const auto& uv = in_.texcoords[set];
                out_.texcoords[set].push_back(vec2(dvec2(uv[from[0]]) * w[0] +
                                                   dvec2(uv[from[1]]) * w[1] +
                                                   dvec2(uv[from[2]]) * w[2]));
            }
        if (hasColors_) {
            const auto& c = in_.colors;
            out_.colors.push_back(vec4(dvec4(c[from[0]]) * w[0] + dvec4(c[from[1]]) * w[1] +
                                       dvec4(c[from[2]]) * w[2]));
        }
        return static_cast<std::uint32_t>(out_.positions.size() - 1);
    }

    const Mesh& in_;
    bool textured_ = true;
    Mesh out_;
    std::vector<std::uint32_t> parents_;
    dmat3 normalEye_{1.0}, modelFromNormalEye_{1.0};
    bool hasTexcoords_[2] = {false, false};
    bool hasColors_ = false;
    Welded welded_;
    std::unordered_map<std::uint32_t, std::uint32_t> corners_;
    std::unordered_map<CutKey, std::uint32_t, CutKeyHash> cuts_;
};

// Grid point (a, b) of a triangle cut into n: corner 0 + a/n (corner 1 - corner 0) + b/n
// (corner 2 - corner 0). On an edge it moves to the nearest of the edge's own cuts.
int nearestCut(int step, int n, int cuts) { return (2 * step * cuts + n) / (2 * n); }

// The level triangle t asks for, within the limits.
int levelOf(std::span<const int> levels, std::size_t t) {
    return std::clamp(levels[t], 1, kMaxSubdivisionLevel);
}

void checkSubdivisionInputs(const Mesh& mesh, std::span<const int> levels,
                            std::span<const char> facing) {
    if (mesh.normals.size() != mesh.positions.size())
        throw Error("{}: subdividing needs a normal per vertex", mesh.name);
    if (levels.size() != mesh.triangleCount())
        throw Error("{}: {} subdivision levels for {} triangles", mesh.name, levels.size(),
                    mesh.triangleCount());
    if (!facing.empty() && facing.size() != mesh.triangleCount())
        throw Error("{}: {} facings for {} triangles", mesh.name, facing.size(),
                    mesh.triangleCount());
}

// An edge is cut into the largest level asked for by a triangle on it, except a crease: an
// edge whose triangles give its ends different attributes (a hard edge's normals, a texture
// seam's coordinates, colours) stays as it is. A cut point lies on the edge only up to float
// rounding, so a pixel centre on the edge could change sides, and across a crease that
// changes its colour; on the original edge both sides keep the pixels they had. A contour
// (its triangles face the eye differently) likewise: there the other side is what lies
// behind the surface (the torus at 1920x1080 showed its far side through one such pixel).
struct EdgeUse {
    int cuts = 0;
    std::uint32_t lo = 0,
                  hi = 0; // the first triangle's vertices at the ends (by welded number)
    bool crease = false;
    char facing = 0; // the first triangle's
};

// The cuts of every edge, by the welded numbers of its ends.
class EdgeCuts {
public:
    EdgeCuts(const Mesh& mesh, std::span<const int> levels, std::span<const char> facing,
             const Builder& builder)
        : builder_(builder) {
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
            for (int e = 0; e < 3; ++e)
                addUse(mesh.indices[3 * t + e], mesh.indices[3 * t + (e + 1) % 3],
                       facing.empty() ? char(1) : facing[t], levelOf(levels, t));
        for (auto& [key, use] : uses_)
            if (use.crease) use.cuts = 1;
    }

    int cutsOf(std::uint32_t u, std::uint32_t v) const {
        return uses_.at(edgeKey(builder_.welded(u), builder_.welded(v))).cuts;
    }

private:
    // A triangle facing `faces` and asking for `level` uses the edge from u to v.
    void addUse(std::uint32_t u, std::uint32_t v, char faces, int level) {
        if (builder_.welded(u) > builder_.welded(v)) std::swap(u, v);
        const auto [it, added] = uses_.try_emplace(edgeKey(builder_.welded(u), builder_.welded(v)));
        EdgeUse& use = it->second;
        if (faces != 0 && faces != 1) use.crease = true; // edge-on: on the contour
        if (added) {
            use.lo = u;
            use.hi = v;
            use.facing = faces;
        } else if (!builder_.sameAttributes(use.lo, u) || !builder_.sameAttributes(use.hi, v) ||
                   use.facing != faces) {
            use.crease = true;
        }
        use.cuts = std::max(use.cuts, level);
    }

    const Builder& builder_;
    std::unordered_map<std::uint64_t, EdgeUse> uses_;
};

// What triangle t is cut into: its own level or its edges' largest.
int gridCuts(const Mesh& mesh, std::span<const int> levels, const EdgeCuts& edges, std::size_t t) {
    const std::uint32_t* c = &mesh.indices[3 * t];
    return std::max({levelOf(levels, t), edges.cutsOf(c[0], c[1]), edges.cutsOf(c[1], c[2]),
                     edges.cutsOf(c[2], c[0])});
}

void checkSubdividedTotal(const Mesh& mesh, std::span<const int> levels, const EdgeCuts& edges) {
    std::size_t total = 0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::size_t n = static_cast<std::size_t>(gridCuts(mesh, levels, edges, t));
        total += n * n;
    }
    if (total > kMaxSubdividedTriangles)
        throw Error("{}: subdivided it would have {} triangles, more than shadelab's limit of {}",
                    mesh.name, total, kMaxSubdividedTriangles);
}

// The output vertex of each grid point of triangle c cut into n, (a, b) at b * (n + 1) + a.
void gridVertices(Builder& builder, const EdgeCuts& edges, const std::uint32_t c[3], int n,
                  std::vector<std::uint32_t>& row) {
    const int cuts01 = edges.cutsOf(c[0], c[1]), cuts12 = edges.cutsOf(c[1], c[2]),
              cuts20 = edges.cutsOf(c[2], c[0]);
    row.assign(static_cast<std::size_t>(n + 1) * (n + 1), 0u);
    for (int b = 0; b <= n; ++b)
        for (int a = 0; a + b <= n; ++a) {
            std::uint32_t vertex;
            if (b == 0)
                vertex = builder.onEdge(c[0], c[1], nearestCut(a, n, cuts01), cuts01);
            else if (a + b == n)
                vertex = builder.onEdge(c[1], c[2], nearestCut(b, n, cuts12), cuts12);
            else if (a == 0)
                vertex = builder.onEdge(c[2], c[0], nearestCut(n - b, n, cuts20), cuts20);
            else
                vertex = builder.inside(c, dvec3(n - a - b, a, b) / static_cast<double>(n));
            row[static_cast<std::size_t>(b) * (n + 1) + a] = vertex;
        }
}

// The grid's triangles, in the orientation of their parent.
void gridTriangles(Builder& builder, const std::vector<std::uint32_t>& row, int n,
                   std::uint32_t parent) {
    const auto index = [n](int a, int b) { return static_cast<std::size_t>(b) * (n + 1) + a; };
    for (int b = 0; b < n; ++b)
        for (int a = 0; a + b < n; ++a) {
            builder.triangle(row[index(a, b)], row[index(a + 1, b)], row[index(a, b + 1)], parent);
            if (a + b + 2 <= n)
                builder.triangle(row[index(a + 1, b)], row[index(a + 1, b + 1)],
                                 row[index(a, b + 1)], parent);
        }
}

} // namespace

bool samplesTexture(const Scene& scene, const Mesh& mesh) {
    return mesh.material >= 0 && static_cast<std::size_t>(mesh.material) < scene.materials.size() &&
           scene.materials[mesh.material].baseColorTexture >= 0;
}

Subdivided subdivide(const Mesh& mesh, std::span<const int> levels, const dmat3& eyeNormalFromModel,
                     bool textured, std::span<const char> facing) {
    checkSubdivisionInputs(mesh, levels, facing);
    Builder builder(mesh, eyeNormalFromModel, textured);
    const EdgeCuts edges(mesh, levels, facing, builder);
    checkSubdividedTotal(mesh, levels, edges);
    std::vector<std::uint32_t> row; // reused: one triangle's grid at a time
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t c[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1],
                                    mesh.indices[3 * t + 2]};
        const int n = gridCuts(mesh, levels, edges, t);
        gridVertices(builder, edges, c, n, row);
        gridTriangles(builder, row, n, static_cast<std::uint32_t>(t));
    }
    return builder.finish();
}

} // namespace shadelab
