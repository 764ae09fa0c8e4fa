#pragma once
// The viewer's camera: an eye orbiting a target point (the scene's bounding-sphere centre, or
// --target) at some distance, in world space. Until the user drags or zooms it is inactive, and
// the viewer leaves the camera to the render options, so an untouched window shows exactly
// what `shadelab render` draws with the same options.
#include "core/math.h"

namespace shadelab::viewer {

class OrbitCamera {
public:
    // Takes over from the camera the last frame used.
    void begin(const dvec3& eyeWorld, const dvec3& targetWorld, const dvec3& upWorld);
    void reset() { active_ = false; }
    bool active() const { return active_; }

    // Turns the eye around the target: yaw about `up`, pitch about the camera's right axis
    // (kept short of the poles, so lookAt's up never lines up with the view direction).
    void rotate(double yawRadians, double pitchRadians);
    // Moves the eye towards the target (steps > 0) or away from it, by a factor per step.
    void zoom(double steps);

    dvec3 eye() const { return target_ + direction_ * distance_; }
    dvec3 target() const { return target_; }

private:
    bool active_ = false;
    dvec3 target_{0.0};
    dvec3 direction_{0.0, 0.0, 1.0}; // unit, from the target to the eye
    dvec3 up_{0.0, 1.0, 0.0};
    double distance_ = 1.0;
    double initialDistance_ = 1.0;
};

} // namespace shadelab::viewer
