#pragma once
// Angles between normals and directions, as the fewer-triangles bound takes them
// (choice/block_bound.h, choice/chart_data.h).
#include <algorithm>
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

} // namespace shadelab::choice
