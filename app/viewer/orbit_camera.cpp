#include "viewer/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

namespace shadelab::viewer {
namespace {
dvec3 rotated(const dvec3& v, double radians, const dvec3& axis) {
    return dvec3(glm::rotate(dmat4(1.0), radians, axis) * dvec4(v, 0.0));
}
} // namespace

void OrbitCamera::begin(const dvec3& eyeWorld, const dvec3& targetWorld, const dvec3& upWorld) {
    target_ = targetWorld;
    up_ = glm::normalize(upWorld);
    distance_ = std::max(glm::length(eyeWorld - targetWorld), 1e-9);
    initialDistance_ = distance_;
    direction_ = (eyeWorld - targetWorld) / distance_;
    active_ = true;
}

void OrbitCamera::rotate(double yawRadians, double pitchRadians) {
    dvec3 direction = rotated(direction_, yawRadians, up_);
    // Keep at least ~1 degree from either pole.
    constexpr double kPoleMargin = 0.02;
    const double polar = std::acos(std::clamp(glm::dot(direction, up_), -1.0, 1.0));
    const double newPolar =
        std::clamp(polar - pitchRadians, kPoleMargin, glm::pi<double>() - kPoleMargin);
    const dvec3 right = glm::cross(up_, direction);
    // A positive turn about right = up x direction moves the eye down, away from `up`.
    if (glm::length(right) > 1e-12)
        direction = rotated(direction, newPolar - polar, glm::normalize(right));
    direction_ = glm::normalize(direction);
}

void OrbitCamera::zoom(double steps) {
    // Within 1/100 and 100 times the starting distance: far enough either way, never zero.
    distance_ = std::clamp(distance_ * std::pow(0.9, steps), initialDistance_ * 0.01,
                           initialDistance_ * 100.0);
}

} // namespace shadelab::viewer
