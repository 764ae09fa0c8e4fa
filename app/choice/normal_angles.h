#pragma once
// Angles between normals and directions, as the fewer-triangles bound takes them
// (choice/block_bound.h, choice/chart_data.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>

#include "core/math.h"

namespace shadelab::choice {

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

inline double angleBetween(const dvec3& a, const dvec3& b) {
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
inline double turnOf(double moved, double distance) {
    if (!(distance > 0.0)) return kNoBound;
    return moved >= distance ? std::numbers::pi : std::asin(moved / distance);
}

// The shortest unit blend of `normals`: no blend of them is shorter than their least dot
// product with their normalised sum (|a| >= a . m for a unit m).
inline double shortestBlend(std::initializer_list<dvec3> normals) {
    dvec3 sum(0.0);
    for (const dvec3& n : normals)
        sum += n;
    const double length = glm::length(sum);
    if (!(length > 0.0)) return 0.0;
    double least = kNoBound;
    for (const dvec3& n : normals)
        least = std::min(least, glm::dot(n, sum / length));
    return least;
}

// How fast the unit normal interpolated on a triangle turns per unit length: the operator norm
// of the blend's Jacobian (the largest generalised eigenvalue of N^T N against E^T E) over the
// blend's shortest length.
inline double normalTurnRate(const std::array<dvec3, 3>& p, const std::array<dvec3, 3>& n) {
    const dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const dvec3 n1 = n[1] - n[0], n2 = n[2] - n[0];
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double h11 = glm::dot(n1, n1), h12 = glm::dot(n1, n2), h22 = glm::dot(n2, n2);
    const double a = g11 * g22 - g12 * g12;
    if (!(a > 1e-24 * g11 * g22)) return kNoBound; // a degenerate triangle
    const double b = h11 * g22 + h22 * g11 - 2.0 * h12 * g12;
    const double c = h11 * h22 - h12 * h12;
    const double largest = (b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c))) / (2.0 * a);
    const double shortest = shortestBlend({n[0], n[1], n[2]});
    return shortest > 0.0 ? std::sqrt(std::max(0.0, largest)) / shortest : kNoBound;
}

} // namespace shadelab::choice
