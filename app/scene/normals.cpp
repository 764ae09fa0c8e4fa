#include "scene/normals.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace shadelab {
namespace {

struct PositionKey {
    std::uint32_t bits[3];
    bool operator==(const PositionKey& o) const {
        return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
    }
};
struct PositionKeyHash {
    std::size_t operator()(const PositionKey& k) const {
        return (std::size_t{k.bits[0]} * 73856093u) ^ (std::size_t{k.bits[1]} * 19349663u) ^
               (std::size_t{k.bits[2]} * 83492791u);
    }
};
PositionKey keyOf(vec3 p) {
    if (p.x == 0.0f) p.x = 0.0f; // -0 and +0 are one position
    if (p.y == 0.0f) p.y = 0.0f;
    if (p.z == 0.0f) p.z = 0.0f;
    PositionKey key{};
    std::memcpy(key.bits, &p, sizeof key.bits);
    return key;
}

double angleBetween(const dvec3& u, const dvec3& v) {
    const double lu = glm::length(u), lv = glm::length(v);
    if (lu == 0.0 || lv == 0.0) return 0.0;
    return std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0, 1.0));
}

} // namespace

vec3 faceNormal(const vec3& a, const vec3& b, const vec3& c) {
    const dvec3 n = glm::cross(dvec3(b) - dvec3(a), dvec3(c) - dvec3(a));
    const double length = glm::length(n);
    return length > 0.0 ? vec3(n / length) : vec3(0.0f);
}

std::vector<std::uint32_t> weldPositions(const std::vector<vec3>& positions,
                                         std::size_t* weldedCount) {
    std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash> weldedIndex;
    std::vector<std::uint32_t> welded(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i)
        welded[i] =
            weldedIndex
                .try_emplace(keyOf(positions[i]), static_cast<std::uint32_t>(weldedIndex.size()))
                .first->second;
    if (weldedCount) *weldedCount = weldedIndex.size();
    return welded;
}

std::vector<vec3> averagedNormals(const Mesh& mesh) {
    std::size_t weldedCount = 0;
    const std::vector<std::uint32_t> welded = weldPositions(mesh.positions, &weldedCount);

    std::vector<dvec3> sums(weldedCount, dvec3(0.0));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        const dvec3 p[3] = {dvec3(mesh.positions[v[0]]), dvec3(mesh.positions[v[1]]),
                            dvec3(mesh.positions[v[2]])};
        const dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double length = glm::length(n);
        if (length == 0.0) continue;
        for (int corner = 0; corner < 3; ++corner) {
            const dvec3& here = p[corner];
            const double angle =
                angleBetween(p[(corner + 1) % 3] - here, p[(corner + 2) % 3] - here);
            sums[welded[v[corner]]] += (n / length) * angle;
        }
    }
    std::vector<vec3> normals(mesh.positions.size());
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const dvec3& sum = sums[welded[i]];
        const double length = glm::length(sum);
        normals[i] = length > 0.0 ? vec3(sum / length) : vec3(0.0f);
    }
    return normals;
}

Mesh unshareVertices(const Mesh& mesh) {
    Mesh out;
    out.name = mesh.name;
    out.material = mesh.material;
    const std::size_t n = mesh.indices.size();
    out.positions.reserve(n);
    out.indices.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t v = mesh.indices[i];
        out.positions.push_back(mesh.positions[v]);
        for (int set = 0; set < 2; ++set)
            if (!mesh.texcoords[set].empty()) out.texcoords[set].push_back(mesh.texcoords[set][v]);
        if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[v]);
        out.indices[i] = static_cast<std::uint32_t>(i);
    }
    return out;
}

FaceAttributes faceAttributes(const Mesh& unshared) {
    FaceAttributes out;
    out.centroids.resize(unshared.positions.size());
    out.normals.resize(unshared.positions.size());
    for (std::size_t t = 0; t + 2 < unshared.positions.size(); t += 3) {
        const vec3& a = unshared.positions[t];
        const vec3& b = unshared.positions[t + 1];
        const vec3& c = unshared.positions[t + 2];
        const vec3 centroid = vec3((dvec3(a) + dvec3(b) + dvec3(c)) / 3.0);
        const vec3 normal = faceNormal(a, b, c);
        for (std::size_t k = 0; k < 3; ++k) {
            out.centroids[t + k] = centroid;
            out.normals[t + k] = normal;
        }
    }
    return out;
}

Mesh withNormals(const Mesh& mesh, NormalSource source) {
    if (source == NormalSource::File && !mesh.normals.empty()) return mesh;
    if (source == NormalSource::Averaged) {
        Mesh out = mesh;
        out.normals = averagedNormals(mesh);
        return out;
    }
    Mesh out = unshareVertices(mesh);
    out.normals = faceAttributes(out).normals;
    return out;
}

} // namespace shadelab
