#include "choice/patch_data.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "choice/kept_per_mesh.h"
#include "core/in_halves.h"

namespace shadelab::choice {
namespace {

using Point2 = dvec2;

double cross2(const Point2& a, const Point2& b) { return a.x * b.y - a.y * b.x; }

// The patch's plane: its normal, the axis, and two directions across it.
struct Plane {
    dvec3 axis, u, w;
    Point2 at(const dvec3& x) const { return Point2(glm::dot(x, u), glm::dot(x, w)); }
};

Plane planeOf(const dvec3& axis) {
    const dvec3 other = std::abs(axis.x) < 0.9 ? dvec3(1.0, 0.0, 0.0) : dvec3(0.0, 1.0, 0.0);
    const dvec3 u = glm::normalize(glm::cross(axis, other));
    return {axis, u, glm::cross(axis, u)};
}

struct MeshView {
    const Mesh& mesh;
    dvec3 position(std::uint32_t v) const { return dvec3(mesh.positions[v]); }
    dvec3 normal(std::uint32_t v) const { return dvec3(mesh.normals[v]); }
};

// The faces' largest angle from the axis; none where one lies within 78 degrees of edge-on to
// the plane or has no area (then the plane does not see it once).
std::optional<double> faceTilt(const MeshView& m, const std::vector<std::uint32_t>& indices,
                               const dvec3& axis) {
    double least = 1.0;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        const dvec3 a = m.position(indices[i]);
        const dvec3 face =
            glm::cross(m.position(indices[i + 1]) - a, m.position(indices[i + 2]) - a);
        const double length = glm::length(face);
        if (length == 0.0) continue; // three vertices on a line (a border's): drawn as nothing
        const double cosine = glm::dot(face, axis) / length;
        if (!(cosine >= kLevelFaceCosine)) return std::nullopt;
        least = std::min(least, cosine);
    }
    return std::acos(std::clamp(least, -1.0, 1.0));
}

// Whether segments pq and rs meet, touching included.
bool segmentsMeet(const Point2& p, const Point2& q, const Point2& r, const Point2& s) {
    const auto side = [](const Point2& a, const Point2& b, const Point2& c) {
        const double x = cross2(b - a, c - a);
        return x > 0.0 ? 1 : x < 0.0 ? -1 : 0;
    };
    const auto within = [](const Point2& a, const Point2& b, const Point2& c) { // c on ab's box
        return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
               std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
    };
    const int d1 = side(r, s, p), d2 = side(r, s, q), d3 = side(p, q, r), d4 = side(p, q, s);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    return (d1 == 0 && within(r, s, p)) || (d2 == 0 && within(r, s, q)) ||
           (d3 == 0 && within(p, q, r)) || (d4 == 0 && within(p, q, s));
}

// Whether the chain is one loop, simple and counter-clockwise over the plane: then a surface of
// faces that all face the axis, with this border, lies over the plane once (its cover of a point
// is the loop's winding number about it).
bool oneSimpleLoop(const MeshView& m, const BoundaryChain& chain, const Plane& plane) {
    const std::vector<DirectedEdge>& edges = chain.edges; // sorted by their first vertex
    const std::size_t n = edges.size();
    if (!chain.ok || n < 3) return false;
    for (std::size_t i = 1; i < n; ++i)
        if (edges[i][0] == edges[i - 1][0]) return false; // the border touches itself
    std::vector<Point2> loop;
    std::uint32_t v = edges[0][0];
    for (std::size_t steps = 0; steps < n; ++steps) {
        loop.push_back(plane.at(m.position(v)));
        const auto next = std::lower_bound(edges.begin(), edges.end(), DirectedEdge{v, 0});
        if (next == edges.end() || (*next)[0] != v) return false;
        v = (*next)[1];
    }
    if (v != edges[0][0]) return false; // more than one loop
    double area = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        area += cross2(loop[i], loop[(i + 1) % n]);
    if (!(area > 0.0)) return false;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 2; j < n; ++j)
            if (!(i == 0 && j == n - 1) &&
                segmentsMeet(loop[i], loop[(i + 1) % n], loop[j], loop[(j + 1) % n]))
                return false;
    return true;
}

using Edge = std::array<std::uint32_t, 2>; // smaller index first

std::vector<Edge> edgesOf(const std::vector<std::uint32_t>& indices) {
    std::vector<Edge> out;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = indices[i + k], b = indices[i + (k + 1) % 3];
            out.push_back({std::min(a, b), std::max(a, b)});
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

// The two drawings at one point of the plane: the level's blend and the patch's.
struct Pair {
    dvec3 coarsePosition, coarseNormal, finePosition, fineNormal;
};

struct GapSum {
    LargestAngle angle;
    double gap = 0.0;
    void add(const Pair& p) {
        const double length = glm::length(p.fineNormal);
        angle.add(p.coarseNormal, length > 0.0 ? p.fineNormal / length : p.fineNormal);
        gap = std::max(gap, glm::length(p.finePosition - p.coarsePosition));
    }
};

struct CoarseTriangle {
    std::array<std::uint32_t, 3> v;
    std::array<Point2, 3> at;
    double twiceArea;
};

// The patch's vertices that the level drops, each at its point of the plane on the level.
bool addDroppedVertices(const MeshView& m, const Plane& plane,
                        const std::vector<CoarseTriangle>& tris,
                        const std::vector<std::uint32_t>& vertices,
                        const std::vector<std::uint32_t>& kept, GapSum& sum) {
    for (const std::uint32_t v : vertices) {
        if (std::binary_search(kept.begin(), kept.end(), v)) continue; // the same point
        const Point2 q = plane.at(m.position(v));
        bool found = false;
        for (const CoarseTriangle& t : tris) {
            const double wb = cross2(q - t.at[0], t.at[2] - t.at[0]) / t.twiceArea;
            const double wc = cross2(t.at[1] - t.at[0], q - t.at[0]) / t.twiceArea;
            const double wa = 1.0 - wb - wc;
            constexpr double e = -1e-9;
            if (wa < e || wb < e || wc < e) continue;
            const dvec3 w(wa, wb, wc);
            Pair p{dvec3(0.0), dvec3(0.0), m.position(v), m.normal(v)};
            for (int i = 0; i < 3; ++i) {
                p.coarsePosition += w[i] * m.position(t.v[i]);
                p.coarseNormal += w[i] * m.normal(t.v[i]);
            }
            sum.add(p);
            found = true;
            break;
        }
        if (!found) return false; // not over the level: no bound
    }
    return true;
}

// Where an edge of the level crosses an edge of the patch over the plane.
void addCrossings(const MeshView& m, const Plane& plane, const std::vector<Edge>& coarse,
                  const std::vector<Edge>& fine, GapSum& sum) {
    std::vector<std::array<Point2, 2>> fineAt;
    for (const Edge& e : fine)
        fineAt.push_back({plane.at(m.position(e[0])), plane.at(m.position(e[1]))});
    for (const Edge& c : coarse) {
        if (std::binary_search(fine.begin(), fine.end(), c)) continue; // an edge of both
        const Point2 a = plane.at(m.position(c[0])), b = plane.at(m.position(c[1]));
        const Point2 lo = glm::min(a, b), hi = glm::max(a, b), r = b - a;
        for (std::size_t i = 0; i < fine.size(); ++i) {
            const Point2 p = fineAt[i][0], q = fineAt[i][1];
            if (std::max(p.x, q.x) < lo.x || std::min(p.x, q.x) > hi.x ||
                std::max(p.y, q.y) < lo.y || std::min(p.y, q.y) > hi.y)
                continue;
            const Point2 s = q - p;
            const double den = cross2(r, s);
            if (den == 0.0) continue; // parallel: their shared points are vertices, counted
            const double t = cross2(p - a, s) / den, u = cross2(p - a, r) / den;
            if (!(t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0)) continue;
            const Edge& f = fine[i];
            sum.add({glm::mix(m.position(c[0]), m.position(c[1]), t),
                     glm::mix(m.normal(c[0]), m.normal(c[1]), t),
                     glm::mix(m.position(f[0]), m.position(f[1]), u),
                     glm::mix(m.normal(f[0]), m.normal(f[1]), u)});
        }
    }
}

// The widest angle between two vertex normals of one triangle of `indices`.
double widestAngle(const MeshView& m, const std::vector<std::uint32_t>& indices) {
    double widest = 0.0;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        for (int k = 0; k < 3; ++k)
            widest = std::max(
                widest, angleBetween(m.normal(indices[i + k]), m.normal(indices[i + (k + 1) % 3])));
    return widest;
}

// The longest edge of the triangles of `indices`, and their normals' largest turn rate.
double longestEdge(const MeshView& m, const std::vector<std::uint32_t>& indices) {
    double longest = 0.0;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        for (int k = 0; k < 3; ++k)
            longest = std::max(longest, glm::length(m.position(indices[i + k]) -
                                                    m.position(indices[i + (k + 1) % 3])));
    return longest;
}

double largestTurn(const MeshView& m, const std::vector<std::uint32_t>& indices) {
    double largest = 0.0;
    std::array<dvec3, 3> p, n;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        for (int k = 0; k < 3; ++k) {
            p[k] = m.position(indices[i + k]);
            n[k] = m.normal(indices[i + k]);
        }
        if (glm::length(glm::cross(p[1] - p[0], p[2] - p[0])) == 0.0) continue; // on a line
        largest = std::max(largest, normalTurnRate(p, n));
    }
    return largest;
}

// What every level of a patch is compared with: the patch's triangles, their edges, their
// longest edge and the widest angle between two normals of one of them (once per patch).
struct FineSide {
    std::vector<std::uint32_t> indices;
    std::vector<Edge> edges;
    double longestEdge = 0.0, widest = 0.0;
};

// A level against the patch over its plane: the normals compared and the surfaces' distance at
// the overlay's vertices (the patch's dropped vertices, and where the level's edges cross the
// patch's; at the vertices both keep, both drawings are the same), as for a grid's blocks.
PatchLevelGap levelGap(const MeshView& m, const Plane& plane, const PatchGeometry& g,
                       const FineSide& fine, const std::vector<std::uint32_t>& coarse) {
    PatchLevelGap out;
    const std::optional<double> tilt = faceTilt(m, coarse, plane.axis);
    if (!tilt) return out;
    std::vector<CoarseTriangle> tris;
    for (std::size_t i = 0; i + 2 < coarse.size(); i += 3) {
        CoarseTriangle t{{coarse[i], coarse[i + 1], coarse[i + 2]}, {}, 0.0};
        for (int k = 0; k < 3; ++k)
            t.at[k] = plane.at(m.position(t.v[k]));
        t.twiceArea = cross2(t.at[1] - t.at[0], t.at[2] - t.at[0]);
        if (t.twiceArea == 0.0) continue; // on a line: covers no point of the plane
        if (!(t.twiceArea > 0.0) ||
            !(shortestBlend({m.normal(t.v[0]), m.normal(t.v[1]), m.normal(t.v[2])}) > 0.5))
            return out;
        tris.push_back(t);
    }
    std::vector<std::uint32_t> kept(coarse);
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    GapSum sum;
    if (!addDroppedVertices(m, plane, tris, g.vertices, kept, sum)) return out;
    addCrossings(m, plane, edgesOf(coarse), fine.edges, sum);
    out.valid = true;
    out.tilt = *tilt;
    // Between the overlay's vertices, on a piece of one level triangle and one patch triangle,
    // both unit normals move along short arcs: the patch's normals by at most the widest angle
    // between two normals of one of its triangles, the level's by at most its turn rate across
    // the piece, which lies over one patch triangle (no wider than its longest edge, 1 / cos(tilt)
    // longer on the level). That arc is the grid's remainder's 2 spread (docs/auto.md "Fewer
    // triangles").
    const double across = fine.longestEdge / std::cos(*tilt);
    const double arc = std::max(largestTurn(m, coarse) * across, fine.widest);
    out.phi0 = sum.angle.radians() + std::pow(arc, 3.0) / 8.0;
    out.gap = sum.gap;
    return out;
}

// More patches than this at one point or in one cell, more than this many other sheets in
// reach, two steps of more than 4 x this many patches, or a ring of more than 8 patches'
// triangles: a crowd (a hub of fins, a stack of layers), kept as it is, and what finding it
// costs is bounded.
constexpr std::size_t kCrowded = 256;

// The triangles at each vertex (offsets into one list), and the patch of each triangle.
struct Adjacency {
    std::vector<std::uint32_t> first, triangles; // first[v] .. first[v + 1]
    std::vector<std::uint32_t> patchOf;
};

Adjacency adjacencyOf(const Mesh& mesh, const std::vector<MeshPatch>& patches) {
    Adjacency a;
    a.first.assign(mesh.positions.size() + 1, 0);
    for (const std::uint32_t v : mesh.indices)
        ++a.first[v + 1];
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        a.first[v + 1] += a.first[v];
    a.triangles.resize(mesh.indices.size());
    std::vector<std::uint32_t> at(a.first.begin(), a.first.end() - 1);
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        a.triangles[at[mesh.indices[i]]++] = static_cast<std::uint32_t>(i / 3);
    a.patchOf.resize(mesh.triangleCount());
    for (std::size_t p = 0; p < patches.size(); ++p)
        for (const std::uint32_t t : patches[p].triangles)
            a.patchOf[t] = static_cast<std::uint32_t>(p);
    return a;
}

// The ring's triangles, the normals' turn rate over the patch and its ring, and how far the
// ring reaches past the patch (its triangles' least height).
bool ringOf(const MeshView& m, const Adjacency& a, std::uint32_t patch, const MeshPatch& mp,
            PatchGeometry& g) {
    for (const std::uint32_t v : g.vertices)
        for (std::uint32_t i = a.first[v]; i < a.first[v + 1]; ++i) {
            if (a.patchOf[a.triangles[i]] != patch) g.ring.push_back(a.triangles[i]);
            if (g.ring.size() > 8 * kPatchTriangles) return false; // a hub: crowded
        }
    std::sort(g.ring.begin(), g.ring.end());
    g.ring.erase(std::unique(g.ring.begin(), g.ring.end()), g.ring.end());
    const auto corners = [&](std::uint32_t t, std::array<dvec3, 3>& p, std::array<dvec3, 3>& n) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.mesh.indices[3 * std::size_t{t} + k];
            p[k] = m.position(v);
            n[k] = m.normal(v);
        }
    };
    g.turn = 0.0;
    g.ringWidth = g.ring.empty() ? kNoBound : 0.0;
    double width = kNoBound;
    std::array<dvec3, 3> p, n;
    const std::vector<std::uint32_t>* lists[] = {&mp.triangles, &g.ring};
    for (const std::vector<std::uint32_t>* list : lists)
        for (const std::uint32_t t : *list) {
            corners(t, p, n);
            g.turn = std::max(g.turn, normalTurnRate(p, n));
            if (list != &g.ring) continue;
            const double twice = glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
            const double longest = std::max(
                {glm::length(p[1] - p[0]), glm::length(p[2] - p[1]), glm::length(p[0] - p[2])});
            width = std::min(width, longest > 0.0 ? twice / longest : 0.0);
        }
    if (!g.ring.empty()) g.ringWidth = width;
    return true;
}

PatchGeometry geometryOf(const MeshView& m, const Adjacency& a, std::uint32_t patch,
                         const MeshPatch& mp) {
    PatchGeometry g;
    FineSide fine{patchIndices(m.mesh, mp), {}, 0.0, 0.0};
    const dvec3 sum = meanFace(m.mesh, fine.indices);
    // A patch grows only over triangles with an area; one without is a patch of its own.
    g.drawsNothing = mp.triangles.size() == 1 && sum == dvec3(0.0);
    g.vertices = fine.indices;
    std::sort(g.vertices.begin(), g.vertices.end());
    g.vertices.erase(std::unique(g.vertices.begin(), g.vertices.end()), g.vertices.end());
    dvec3 middle(0.0);
    for (const std::uint32_t v : g.vertices)
        middle += m.position(v) / static_cast<double>(g.vertices.size());
    double nearest = kNoBound;
    for (const std::uint32_t v : g.vertices)
        if (const double d = glm::length(m.position(v) - middle); d < nearest) {
            nearest = d;
            g.centre = v;
        }
    g.crowded = !ringOf(m, a, patch, mp, g);
    g.longestEdge = fine.longestEdge = longestEdge(m, fine.indices);
    if (g.crowded) return g;
    if (!(glm::length(sum) > 0.0) || !std::isfinite(glm::length(sum))) return g;
    g.axis = glm::normalize(sum);
    const Plane plane = planeOf(g.axis);
    const std::optional<double> tilt = faceTilt(m, fine.indices, g.axis);
    g.overPlane = tilt && oneSimpleLoop(m, boundaryChain(fine.indices), plane);
    if (!g.overPlane) return g;
    g.tilt = *tilt;
    fine.edges = edgesOf(fine.indices);
    fine.widest = widestAngle(m, fine.indices);
    for (std::size_t level = 0; level < kPatchLevelCount; ++level)
        if (!mp.levels[level].empty())
            g.levels[level] = levelGap(m, plane, g, fine, mp.levels[level]);
    return g;
}

// The patches that share a vertex or a vertex's position with each patch (one sheet with it),
// sorted.
std::vector<std::vector<std::uint32_t>> neighboursOf(const Mesh& mesh, const Adjacency& a,
                                                     std::vector<PatchGeometry>& geometry) {
    const std::size_t patches = geometry.size();
    std::vector<std::uint32_t> byPosition(mesh.positions.size());
    for (std::uint32_t v = 0; v < byPosition.size(); ++v)
        byPosition[v] = v;
    const auto key = [&](std::uint32_t v) {
        const vec3& p = mesh.positions[v];
        return std::array<float, 3>{p.x, p.y, p.z};
    };
    std::sort(byPosition.begin(), byPosition.end(),
              [&](std::uint32_t x, std::uint32_t y) { return key(x) < key(y); });
    std::vector<std::vector<std::uint32_t>> out(patches);
    std::vector<std::uint32_t> here;
    for (std::size_t i = 0; i < byPosition.size();) {
        std::size_t j = i;
        here.clear();
        for (; j < byPosition.size() && key(byPosition[j]) == key(byPosition[i]); ++j)
            for (std::uint32_t k = a.first[byPosition[j]]; k < a.first[byPosition[j] + 1]; ++k)
                if (const std::uint32_t p = a.patchOf[a.triangles[k]]; !geometry[p].drawsNothing)
                    here.push_back(p);
        std::sort(here.begin(), here.end());
        here.erase(std::unique(here.begin(), here.end()), here.end());
        if (here.size() > kCrowded) // a point many patches meet at: none of them is simplified
            for (const std::uint32_t p : here)
                geometry[p].crowded = true;
        else if (here.size() > 1)
            for (const std::uint32_t p : here)
                out[p].insert(out[p].end(), here.begin(), here.end());
        i = j;
    }
    for (std::vector<std::uint32_t>& n : out) {
        std::sort(n.begin(), n.end());
        n.erase(std::unique(n.begin(), n.end()), n.end());
    }
    return out;
}

// The patches within two steps of each (neighbours, and their neighbours): the same sheet as it,
// sorted.
std::vector<std::vector<std::uint32_t>> nearPatches(const Mesh& mesh, const Adjacency& a,
                                                    std::vector<PatchGeometry>& geometry) {
    const std::vector<std::vector<std::uint32_t>> one = neighboursOf(mesh, a, geometry);
    std::vector<std::vector<std::uint32_t>> two(geometry.size());
    for (std::size_t p = 0; p < geometry.size(); ++p) {
        if (geometry[p].crowded) continue;
        two[p] = one[p];
        for (const std::uint32_t q : one[p]) {
            if (two[p].size() + one[q].size() > 4 * kCrowded) {
                geometry[p].crowded = true;
                break;
            }
            two[p].insert(two[p].end(), one[q].begin(), one[q].end());
        }
        std::sort(two[p].begin(), two[p].end());
        two[p].erase(std::unique(two[p].begin(), two[p].end()), two[p].end());
    }
    return two;
}

// How near two patches' triangles come, at least: their vertices' least distance, less both
// patches' longest edges (a point of a triangle lies within its longest edge of a vertex).
double vertexDistance(const Mesh& mesh, const PatchGeometry& p, const PatchGeometry& o) {
    const double edges = p.longestEdge + o.longestEdge;
    double least = kNoBound;
    for (const std::uint32_t x : p.vertices)
        for (const std::uint32_t y : o.vertices) {
            least =
                std::min(least, glm::length(dvec3(mesh.positions[x]) - dvec3(mesh.positions[y])));
            if (least <= edges) return 0.0; // as near as can be told
        }
    return std::max(0.0, least - edges);
}

// How near a patch more than two steps away comes to each (PatchGeometry::otherSheet), through
// cells of 3 e a side (e: the longest edge of any patch): a patch with no vertex in a cell next
// to one of this patch's cells has every vertex 3 e away, so its triangles e; one that has is
// measured vertex by vertex.
void otherSheets(const Mesh& mesh, const Adjacency& a, std::vector<PatchGeometry>& geometry) {
    double longest = 0.0;
    for (const PatchGeometry& g : geometry)
        longest = std::max(longest, g.longestEdge);
    if (!(longest > 0.0) || !std::isfinite(longest)) return;
    const double cell = 3.0 * longest;
    const auto key = [&](const vec3& x) { // clamped: far cells merge, which only finds more
        const dvec3 c = glm::clamp(glm::floor(dvec3(x) / cell), dvec3(-1e9), dvec3(1e9));
        return std::array<int, 3>{int(c.x), int(c.y), int(c.z)};
    };
    std::vector<std::pair<std::array<int, 3>, std::uint32_t>> occupied; // cell, patch
    for (std::uint32_t p = 0; p < geometry.size(); ++p)
        for (const std::uint32_t v : geometry[p].vertices)
            if (!geometry[p].drawsNothing) occupied.push_back({key(mesh.positions[v]), p});
    std::sort(occupied.begin(), occupied.end());
    occupied.erase(std::unique(occupied.begin(), occupied.end()), occupied.end());
    const std::vector<std::vector<std::uint32_t>> near = nearPatches(mesh, a, geometry);
    std::vector<std::uint32_t> found;
    std::vector<std::array<int, 3>> cells;
    for (std::uint32_t p = 0; p < geometry.size(); ++p) {
        PatchGeometry& g = geometry[p];
        found.clear();
        cells.clear();
        for (const std::uint32_t v : g.vertices)
            cells.push_back(key(mesh.positions[v]));
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        for (const std::array<int, 3>& at : cells)
            for (int d = 0; d < 27 && !g.crowded; ++d) {
                const std::array<int, 3> c{at[0] + d % 3 - 1, at[1] + d / 3 % 3 - 1,
                                           at[2] + d / 9 - 1};
                auto i = std::lower_bound(occupied.begin(), occupied.end(),
                                          std::make_pair(c, std::uint32_t{0}));
                // Bounded: more patches than kCrowded in one cell is a crowd, near.
                for (std::size_t here = 0; i != occupied.end() && i->first == c; ++i) {
                    g.crowded = g.crowded || ++here > kCrowded;
                    if (i->second != p &&
                        !std::binary_search(near[p].begin(), near[p].end(), i->second))
                        found.push_back(i->second);
                }
            }
        std::sort(found.begin(), found.end());
        found.erase(std::unique(found.begin(), found.end()), found.end());
        g.crowded = g.crowded || found.size() > kCrowded;
        double nearest = g.crowded ? 0.0 : longest;
        for (std::size_t k = 0; k < found.size() && !g.crowded && nearest > 0.0; ++k)
            nearest = std::min(nearest, vertexDistance(mesh, g, geometry[found[k]]));
        g.otherSheet = nearest;
    }
}

std::shared_ptr<const PatchData> buildPatchData(const Mesh& mesh) {
    auto out = std::make_shared<PatchData>();
    out->vertices = mesh.positions.size();
    out->indices = mesh.indices.size();
    out->patches = meshPatches(mesh);
    const Adjacency a = adjacencyOf(mesh, out->patches);
    const MeshView m{mesh};
    out->geometry.resize(out->patches.size());
    inHalves(
        out->patches.size(), 2,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t p = begin; p < end; ++p)
                out->geometry[p] = geometryOf(m, a, static_cast<std::uint32_t>(p), out->patches[p]);
        },
        64);
    otherSheets(mesh, a, out->geometry);
    return out;
}

} // namespace

std::shared_ptr<const PatchData> patchData(const Mesh& mesh) {
    return keptPerMesh<PatchData>(mesh, buildPatchData);
}

} // namespace shadelab::choice
