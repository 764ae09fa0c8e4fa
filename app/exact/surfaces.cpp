#include "exact/surfaces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace shadelab::exact {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double evaluate(const std::array<double, 5>& c, int degree, double x) {
    double value = c[static_cast<std::size_t>(degree)];
    for (int k = degree - 1; k >= 0; --k)
        value = value * x + c[static_cast<std::size_t>(k)];
    return value;
}

// The root of a polynomial that is monotonic on [a, b] with value(a), value(b) of opposite
// signs: Newton's method, falling back to bisection whenever a step leaves the bracket, until
// the bracket is a few ulps wide.
double rootInBracket(const std::array<double, 5>& c, const std::array<double, 5>& derivative,
                     int degree, double a, double b, double valueA) {
    double x = 0.5 * (a + b);
    for (int iteration = 0; iteration < 200; ++iteration) {
        const double value = evaluate(c, degree, x);
        if (value == 0.0) return x;
        if ((value < 0.0) == (valueA < 0.0)) {
            a = x;
            valueA = value;
        } else {
            b = x;
        }
        const double width = b - a;
        if (!(width > 4.0 * std::numeric_limits<double>::epsilon() *
                          std::max({1.0, std::abs(a), std::abs(b)})))
            return 0.5 * (a + b);
        const double slope = evaluate(derivative, degree - 1, x);
        double next = slope != 0.0 ? x - value / slope : a + 0.5 * width;
        if (!(next > a && next < b)) next = a + 0.5 * width;
        x = next;
    }
    return x;
}

// u turns around Y from +Z towards +X, as uvSphere() and torus() lay it out.
double longitudeU(double x, double z) {
    const double u = std::atan2(x, z) / kTwoPi;
    return u < 0.0 ? u + 1.0 : u;
}

} // namespace

int polynomialRoots(const std::array<double, 5>& c, int degree, double lo, double hi,
                    std::array<double, 4>& roots) {
    if (!(lo <= hi)) return 0;
    if (degree == 1) {
        const double x = -c[0] / c[1];
        if (!(x >= lo && x <= hi)) return 0;
        roots[0] = x;
        return 1;
    }
    std::array<double, 5> derivative{};
    for (int k = 0; k < degree; ++k)
        derivative[static_cast<std::size_t>(k)] = (k + 1) * c[static_cast<std::size_t>(k + 1)];
    std::array<double, 4> critical{};
    const int criticalCount = polynomialRoots(derivative, degree - 1, lo, hi, critical);

    // The polynomial is monotonic between consecutive points of lo, critical..., hi.
    int count = 0;
    const auto add = [&](double x) {
        if (count > 0 && roots[static_cast<std::size_t>(count - 1)] == x) return;
        if (count < 4) roots[static_cast<std::size_t>(count++)] = x;
    };
    double a = lo, valueA = evaluate(c, degree, lo);
    for (int i = 0; i <= criticalCount; ++i) {
        const double b = i < criticalCount ? critical[static_cast<std::size_t>(i)] : hi;
        const double valueB = evaluate(c, degree, b);
        if (valueA == 0.0)
            add(a);
        else if (valueB != 0.0 && (valueA < 0.0) != (valueB < 0.0))
            add(rootInBracket(c, derivative, degree, a, b, valueA));
        a = b;
        valueA = valueB;
    }
    if (valueA == 0.0) add(a);
    return count;
}

void intersectSphere(const AnalyticSurface& sphere, const RayModel& ray, double tMin, double tMax,
                     HitList& hits) {
    // From the point of the ray closest to the centre the two hits are +-h away, and
    // r^2 - |closest|^2 is computed from the perpendicular offset itself rather than as
    // b^2 - c, which loses the digits of a distant origin.
    const double r = sphere.radius;
    const double tClosest = -glm::dot(ray.origin, ray.direction);
    const dvec3 closest = ray.origin + tClosest * ray.direction;
    const double h2 = r * r - glm::dot(closest, closest);
    if (!(h2 >= 0.0)) return;
    const double h = std::sqrt(h2);
    for (const double t : {tClosest - h, tClosest + h}) {
        if (!(t >= tMin && t <= tMax)) continue;
        const dvec3 normal = glm::normalize(ray.origin + t * ray.direction);
        // v = 0 at the north pole (+Y), 1 at the south pole.
        const double v = std::acos(std::clamp(normal.y, -1.0, 1.0)) / std::numbers::pi;
        hits.insert({t, normal, dvec2(longitudeU(normal.x, normal.z), v)});
        if (h == 0.0) break; // tangent: one point
    }
}

void intersectTorus(const AnalyticSurface& torus, const RayModel& ray, double tMin, double tMax,
                    HitList& hits) {
    // f(P) = (|P|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + z^2) along the ray, as a quartic in s, the
    // distance from the ray's point closest to the centre: there |P|^2 = |closest|^2 + s^2,
    // no cubic term, and every coefficient is of the size of the torus, whatever the origin.
    const double R = torus.majorRadius, r = torus.minorRadius;
    const double tClosest = -glm::dot(ray.origin, ray.direction);
    const dvec3 o = ray.origin + tClosest * ray.direction;
    const dvec3& d = ray.direction;
    const double bound = (R + r) * (1.0 + 1e-9); // the torus's bounding sphere
    const double offset2 = glm::dot(o, o);
    if (!(offset2 <= bound * bound)) return;
    const double half = std::sqrt(bound * bound - offset2);
    const double lo = std::max(-half, tMin - tClosest), hi = std::min(half, tMax - tClosest);
    if (!(lo <= hi)) return;

    const double k = offset2 + R * R - r * r;
    const double fourR2 = 4.0 * R * R;
    const std::array<double, 5> c{k * k - fourR2 * (o.x * o.x + o.z * o.z),
                                  -2.0 * fourR2 * (o.x * d.x + o.z * d.z),
                                  2.0 * k - fourR2 * (d.x * d.x + d.z * d.z), 0.0, 1.0};
    std::array<double, 4> roots{};
    const int count = polynomialRoots(c, 4, lo, hi, roots);
    for (int i = 0; i < count; ++i) {
        const double t = tClosest + roots[static_cast<std::size_t>(i)];
        const dvec3 p = ray.origin + t * ray.direction;
        // The normal from the nearest point of the tube's centre circle: exact, and no
        // gradient of a quartic to lose digits in.
        const dvec3 radial = glm::normalize(dvec3(p.x, 0.0, p.z));
        const dvec3 normal = glm::normalize(p - R * radial);
        // torus(): normal = cos(theta) radial - sin(theta) Y, v = theta / 2 pi.
        double v = std::atan2(-normal.y, glm::dot(normal, radial)) / kTwoPi;
        if (v < 0.0) v += 1.0;
        hits.insert({t, normal, dvec2(longitudeU(p.x, p.z), v)});
    }
}

void intersectPlane(const AnalyticSurface& plane, const RayModel& ray, double tMin, double tMax,
                    HitList& hits) {
    if (ray.direction.y == 0.0) return; // in or parallel to the plane: no area is hit
    const double t = -ray.origin.y / ray.direction.y;
    if (!(t >= tMin && t <= tMax)) return;
    const dvec3 p = ray.origin + t * ray.direction;
    const double h = plane.halfExtent;
    if (!(std::abs(p.x) <= h && std::abs(p.z) <= h)) return;
    // plane(): x = (2u - 1) h, z = (2v - 1) h.
    hits.insert({t, dvec3(0.0, 1.0, 0.0), dvec2(0.5 * (p.x / h + 1.0), 0.5 * (p.z / h + 1.0))});
}

bool rayHitsBox(const Box& box, const dvec3& origin, const dvec3& inverseDirection, double tMin,
                double tMax, double* entry) {
    for (int axis = 0; axis < 3; ++axis) {
        double t0 = (box.min[axis] - origin[axis]) * inverseDirection[axis];
        double t1 = (box.max[axis] - origin[axis]) * inverseDirection[axis];
        if (t0 > t1) std::swap(t0, t1);
        // NaN (origin on a slab of a direction parallel to it) keeps the interval as it is.
        if (t0 > tMin) tMin = t0;
        if (t1 < tMax) tMax = t1;
        if (tMin > tMax) return false;
    }
    if (entry) *entry = tMin;
    return true;
}

} // namespace shadelab::exact
