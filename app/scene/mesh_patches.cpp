#include "scene/mesh_patches.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "core/in_halves.h"

namespace shadelab {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// A triangle that can lie in a patch: three vertices, and an area.
bool drawable(const Mesh& mesh, std::size_t t) {
    const std::uint32_t* v = &mesh.indices[3 * t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) return false;
    const dvec3 a(mesh.positions[v[0]]), b(mesh.positions[v[1]]), c(mesh.positions[v[2]]);
    const double area = glm::length(glm::cross(b - a, c - a));
    return area > 0.0 && std::isfinite(area);
}

dvec3 faceNormal(const Mesh& mesh, std::size_t t) {
    const std::uint32_t* v = &mesh.indices[3 * t];
    const dvec3 a(mesh.positions[v[0]]), b(mesh.positions[v[1]]), c(mesh.positions[v[2]]);
    return glm::normalize(glm::cross(b - a, c - a));
}

// Each triangle's neighbours across its three edges: the one other triangle that uses the edge
// the other way round, or none (a border, a seam, an edge used more than twice or twice the same
// way).
std::vector<std::array<std::uint32_t, 3>> edgeNeighbours(const Mesh& mesh) {
    struct Use {
        std::uint64_t key; // the edge, smaller index first
        std::uint32_t triangle;
        std::uint8_t corner; // the edge from this corner to the next
        bool forward;        // from the smaller index to the larger
    };
    const std::size_t n = mesh.triangleCount();
    std::vector<Use> uses;
    uses.reserve(3 * n);
    for (std::size_t t = 0; t < n; ++t)
        for (std::uint8_t k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
            const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
            uses.push_back({lo << 32 | hi, static_cast<std::uint32_t>(t), k, a < b});
        }
    std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) { return x.key < y.key; });
    std::vector<std::array<std::uint32_t, 3>> out(n, {kNone, kNone, kNone});
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        while (j < uses.size() && uses[j].key == uses[i].key)
            ++j;
        if (j - i == 2 && uses[i].forward != uses[i + 1].forward) {
            out[uses[i].triangle][uses[i].corner] = uses[i + 1].triangle;
            out[uses[i + 1].triangle][uses[i + 1].corner] = uses[i].triangle;
        }
        i = j;
    }
    return out;
}

// The patches' triangles: grown breadth first from the first triangle not in one, across edges
// to neighbours whose faces lie within kPatchFaceCosine of its own.
std::vector<MeshPatch> growPatches(const Mesh& mesh,
                                   const std::vector<std::array<std::uint32_t, 3>>& next) {
    const std::size_t n = mesh.triangleCount();
    std::vector<char> good(n), taken(n, 0);
    for (std::size_t t = 0; t < n; ++t)
        good[t] = drawable(mesh, t);
    std::vector<MeshPatch> patches;
    std::deque<std::uint32_t> open;
    for (std::size_t seed = 0; seed < n; ++seed) {
        if (taken[seed]) continue;
        MeshPatch patch;
        taken[seed] = 1;
        patch.triangles.push_back(static_cast<std::uint32_t>(seed));
        if (good[seed]) {
            const dvec3 first = faceNormal(mesh, seed);
            open.assign(1, static_cast<std::uint32_t>(seed));
            while (!open.empty() && patch.triangles.size() < kPatchTriangles) {
                const std::uint32_t t = open.front();
                open.pop_front();
                for (const std::uint32_t u : next[t]) {
                    if (u == kNone || taken[u] || !good[u] ||
                        glm::dot(faceNormal(mesh, u), first) < kPatchFaceCosine)
                        continue;
                    if (patch.triangles.size() == kPatchTriangles) break;
                    taken[u] = 1;
                    patch.triangles.push_back(u);
                    open.push_back(u);
                }
            }
        }
        patches.push_back(std::move(patch));
    }
    return patches;
}

// Whether every edge of the triangles is used at most once each way: an oriented surface, with
// no fold and no edge of more than two triangles.
bool oneWayEdges(const std::vector<std::uint32_t>& indices) {
    std::vector<DirectedEdge> edges;
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
        for (int k = 0; k < 3; ++k)
            edges.push_back({indices[t + k], indices[t + (k + 1) % 3]});
    std::sort(edges.begin(), edges.end());
    return std::adjacent_find(edges.begin(), edges.end()) == edges.end();
}

// Whether every face of `indices` lies within kLevelFaceCosine of `axis`: no face folds back
// against the patch (a sliver across a curved border would, drawn over its neighbour's).
bool facesAlong(const Mesh& mesh, const std::vector<std::uint32_t>& indices, const dvec3& axis) {
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const dvec3 a(mesh.positions[indices[t]]);
        const dvec3 face = glm::cross(dvec3(mesh.positions[indices[t + 1]]) - a,
                                      dvec3(mesh.positions[indices[t + 2]]) - a);
        if (!(glm::dot(face, axis) >= kLevelFaceCosine * glm::length(face) * glm::length(axis)))
            return false;
    }
    return true;
}

// The patch's levels, each simplified from the patch as it is (meshoptimizer, border locked),
// over the patch's own vertices (`local`: the mesh's vertex -> the patch's, kNone elsewhere,
// left as it was found).
void simplifyPatch(const Mesh& mesh, MeshPatch& patch, std::vector<std::uint32_t>& local) {
    if (patch.triangles.size() < 4) return;
    std::vector<std::uint32_t> vertices, indices;
    for (const std::uint32_t t : patch.triangles)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.indices[3 * std::size_t{t} + k];
            if (local[v] == kNone) {
                local[v] = static_cast<std::uint32_t>(vertices.size());
                vertices.push_back(v);
            }
            indices.push_back(local[v]);
        }
    std::vector<float> positions;
    for (const std::uint32_t v : vertices)
        positions.insert(positions.end(),
                         {mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z});
    for (const std::uint32_t v : vertices)
        local[v] = kNone;
    const std::vector<std::uint32_t> global = patchIndices(mesh, patch);
    const BoundaryChain border = boundaryChain(global);
    const dvec3 axis = meanFace(mesh, global);
    std::size_t before = patch.triangles.size();
    for (std::size_t level = 0; level < kPatchLevelCount && border.ok; ++level) {
        std::vector<std::uint32_t> out(indices.size());
        out.resize(meshopt_simplify(out.data(), indices.data(), indices.size(), positions.data(),
                                    vertices.size(), 3 * sizeof(float), 0, kPatchLevelErrors[level],
                                    meshopt_SimplifyLockBorder, nullptr));
        for (std::uint32_t& i : out)
            i = vertices[i];
        const std::size_t triangles = out.size() / 3;
        if (3 * triangles > 2 * before || !oneWayEdges(out) || !facesAlong(mesh, out, axis))
            continue;
        const BoundaryChain chain = boundaryChain(out);
        if (!chain.ok || chain.edges != border.edges) continue;
        patch.levels[level] = std::move(out);
        before = triangles;
    }
}

} // namespace

std::vector<std::uint32_t> patchIndices(const Mesh& mesh, const MeshPatch& patch) {
    std::vector<std::uint32_t> out;
    out.reserve(3 * patch.triangles.size());
    for (const std::uint32_t t : patch.triangles)
        out.insert(out.end(), mesh.indices.begin() + 3 * std::ptrdiff_t{t},
                   mesh.indices.begin() + 3 * std::ptrdiff_t{t} + 3);
    return out;
}

// The patch's mean face (its faces' normals weighted by area), not unit.
dvec3 meanFace(const Mesh& mesh, const std::vector<std::uint32_t>& indices) {
    dvec3 sum(0.0);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const dvec3 a(mesh.positions[indices[t]]);
        sum += glm::cross(dvec3(mesh.positions[indices[t + 1]]) - a,
                          dvec3(mesh.positions[indices[t + 2]]) - a);
    }
    return sum;
}

BoundaryChain boundaryChain(const std::vector<std::uint32_t>& indices) {
    std::vector<DirectedEdge> uses; // each edge, smaller index first; the other way: swapped
    std::vector<DirectedEdge> reversed;
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = indices[t + k], b = indices[t + (k + 1) % 3];
            (a < b ? uses : reversed).push_back(a < b ? DirectedEdge{a, b} : DirectedEdge{b, a});
        }
    std::sort(uses.begin(), uses.end());
    std::sort(reversed.begin(), reversed.end());
    BoundaryChain chain;
    std::size_t i = 0, j = 0;
    while (i < uses.size() || j < reversed.size()) {
        const DirectedEdge e = j == reversed.size() || (i < uses.size() && uses[i] < reversed[j])
                                   ? uses[i]
                                   : reversed[j];
        long net = 0;
        for (; i < uses.size() && uses[i] == e; ++i)
            ++net;
        for (; j < reversed.size() && reversed[j] == e; ++j)
            --net;
        if (net > 1 || net < -1) chain.ok = false;
        if (net == 1) chain.edges.push_back(e);
        if (net == -1) chain.edges.push_back({e[1], e[0]});
    }
    std::sort(chain.edges.begin(), chain.edges.end());
    return chain;
}

std::vector<MeshPatch> meshPatches(const Mesh& mesh) {
    const std::vector<std::array<std::uint32_t, 3>> next = edgeNeighbours(mesh);
    std::vector<MeshPatch> patches = growPatches(mesh, next);
    inHalves(
        patches.size(), 2,
        [&](std::size_t begin, std::size_t end) {
            std::vector<std::uint32_t> local(mesh.positions.size(), kNone); // this half's own
            for (std::size_t p = begin; p < end; ++p)
                simplifyPatch(mesh, patches[p], local);
        },
        64);
    return patches;
}

Mesh patchedMesh(const Mesh& mesh, const std::vector<MeshPatch>& patches,
                 const std::vector<std::uint8_t>& levelOf) {
    std::vector<std::uint32_t> indices;
    for (std::size_t p = 0; p < patches.size(); ++p) {
        const std::uint8_t level = p < levelOf.size() ? levelOf[p] : 0;
        if (level > 0 && level <= kPatchLevelCount && !patches[p].levels[level - 1].empty()) {
            const std::vector<std::uint32_t>& simplified = patches[p].levels[level - 1];
            indices.insert(indices.end(), simplified.begin(), simplified.end());
            continue;
        }
        const std::vector<std::uint32_t> own = patchIndices(mesh, patches[p]);
        indices.insert(indices.end(), own.begin(), own.end());
    }
    return withOnlyUsedVertices(mesh, indices);
}

} // namespace shadelab
