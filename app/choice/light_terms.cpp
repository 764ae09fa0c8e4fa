#include "choice/light_terms.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shadelab::choice {
namespace {

// One light's terms (the header's last step), in units of the light's colour times the texel:
// diffuse by phi + dL where N.L can be positive, specular by a tHigh^(a - 1) (2 phi + dL + dV),
// and the specular guard's step where N.L changes sign in the block. kNoBound for a spot light
// or a shininess below 1.
double lightBound(const Frame& frame, const LightEye& light, const SurfaceSpan& span,
                  const RayReach& reach) {
    if (light.spot) return kNoBound;
    const double eyeDistance = glm::length(span.centre) - span.radius;
    const dvec3 v0 = -glm::normalize(span.centre);
    const double viewSpread = turnOf(span.radius, eyeDistance);
    const double viewMove = turnOf(reach.run, eyeDistance);
    dvec3 l0;
    double lightSpread = 0.0, lightMove = 0.0;
    if (light.position.w != 0.0f) {
        const dvec3 toLight = dvec3(light.position) / double(light.position.w) - span.centre;
        const double distance = glm::length(toLight) - span.radius;
        l0 = glm::normalize(toLight);
        lightSpread = turnOf(span.radius, distance);
        lightMove = turnOf(reach.run, distance);
    } else {
        l0 = glm::normalize(dvec3(light.position));
    }
    const double kd = std::max({light.diffuse.x, light.diffuse.y, light.diffuse.z});
    const double ks = std::max({light.specular.x, light.specular.y, light.specular.z});
    const double phi = reach.phi, a = static_cast<double>(frame.shininess);
    // N.L over both drawings: N within spread + phi of n0, L within lightSpread of l0.
    const dvec3 n0 = span.normal;
    const double nl = angleBetween(n0, l0);
    const double nlTurn = span.spread + phi + lightSpread + lightMove;
    double bound = nl - nlTurn < 0.5 * std::numbers::pi ? kd * (phi + lightMove) : 0.0;
    if (ks <= 0.0) return bound;
    if (a < 1.0) return kNoBound;
    const dvec3 r0v = 2.0 * glm::dot(n0, l0) * n0 - l0;
    const double rv = angleBetween(r0v, v0);
    const double rvTurn =
        2.0 * (span.spread + phi) + lightSpread + lightMove + viewSpread + viewMove;
    const double tHigh =
        rv - rvTurn >= 0.5 * std::numbers::pi ? 0.0 : std::cos(std::max(0.0, rv - rvTurn));
    bound += ks * a * std::pow(tHigh, a - 1.0) * (2.0 * phi + lightMove + viewMove);
    // The guard cuts the highlight off where N.L changes sign inside the block: a step.
    if (frame.specularGuard && nl + nlTurn > 0.5 * std::numbers::pi &&
        nl - nlTurn < 0.5 * std::numbers::pi)
        bound += ks * std::pow(tHigh, a);
    return bound;
}

} // namespace

double lightsBound(const Frame& frame, const SurfaceSpan& span, const RayReach& reach) {
    double bound = 0.0;
    for (const LightEye& light : frame.lights)
        bound += lightBound(frame, light, span, reach);
    return bound;
}

} // namespace shadelab::choice
