#include "choice/triangle_bound.h"

#include <optional>

#include "core/error.h"
#include "core/in_halves.h"
#include "shading/lighting.h"

namespace shadelab::choice {
namespace {

// The second derivative of normalize(v) along a unit direction is at most sqrt(4/3) / |v|^2:
// D2u[h, h] = ((3c^2 - 1) u - 2c h) / |v|^2 with c = u.h, whose squared length 1 + 2c^2 - 3c^4
// peaks at 4/3 (c^2 = 1/3). Its first derivative is at most 1 / |v| (a projection over |v|).
const double kNormalizeCurvature = std::sqrt(4.0 / 3.0);

// The point of triangle abc nearest q (Ericson, Real-Time Collision Detection, 5.1.5).
dvec3 closestPoint(const dvec3& q, const dvec3& a, const dvec3& b, const dvec3& c) {
    const dvec3 ab = b - a, ac = c - a, aq = q - a;
    const double d1 = glm::dot(ab, aq), d2 = glm::dot(ac, aq);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const dvec3 bq = q - b;
    const double d3 = glm::dot(ab, bq), d4 = glm::dot(ac, bq);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
    const dvec3 cq = q - c;
    const double d5 = glm::dot(ab, cq), d6 = glm::dot(ac, cq);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denominator = 1.0 / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

double distanceToSegment(const dvec3& q, const dvec3& a, const dvec3& b) {
    const dvec3 ab = b - a;
    const double length2 = glm::dot(ab, ab);
    const double s = length2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / length2, 0.0, 1.0) : 0.0;
    return glm::length(q - (a + ab * s));
}

// Ericson's closest point divides by the triangle's area: where the corners are collinear or
// equal (two pieces' corners with the same normal) it is the nearest of the three edges.
double distanceToTriangle(const dvec3& q, const dvec3 t[3]) {
    const double d = glm::length(q - closestPoint(q, t[0], t[1], t[2]));
    if (std::isfinite(d)) return d;
    return std::min({distanceToSegment(q, t[0], t[1]), distanceToSegment(q, t[1], t[2]),
                     distanceToSegment(q, t[2], t[0])});
}

// max over the triangle of sum_i b_i |x - x_i|^2 = R^2 - |x - centre|^2: R^2 when the
// circumcentre is inside (not obtuse), else (longest edge / 2)^2, reached at its midpoint.
double rhoSquared(const dvec3 p[3]) {
    const double a2 = glm::dot(p[1] - p[2], p[1] - p[2]);
    const double b2 = glm::dot(p[2] - p[0], p[2] - p[0]);
    const double c2 = glm::dot(p[0] - p[1], p[0] - p[1]);
    const double longest2 = std::max({a2, b2, c2});
    const dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double area2 = glm::dot(n, n); // (2 area)^2
    if (longest2 >= a2 + b2 + c2 - longest2 || !(area2 > 0.0)) return longest2 / 4.0;
    return a2 * b2 * c2 / area2; // R^2 = (abc / (4 area))^2
}

// The operator norm of dN/dx, N the linear blend of the corners' normals u over the triangle p,
// and the largest |N . dN/dx h| over the triangle and unit h (`alongN`: how fast |N| changes,
// which a blend of unit normals keeps small; N . J h is linear in x, so a corner has it).
double normalRate(const dvec3 p[3], const dvec3 u[3], double* alongN) {
    *alongN = 0.0;
    const dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double l1 = glm::length(e1);
    const dvec3 n = glm::cross(e1, e2);
    const double twiceArea = glm::length(n);
    if (!(l1 > 0.0) || !(twiceArea > 0.0)) return 0.0; // no area: no pixel
    // An orthonormal basis of the plane, e1 and e2 in it, and dN/d(s, t) = A G^-1.
    const dvec3 t1 = e1 / l1, t2 = glm::normalize(glm::cross(n, e1));
    const glm::dmat2 g(l1, 0.0, glm::dot(e2, t1), glm::dot(e2, t2)); // columns: e1, e2 in (t1, t2)
    const glm::dmat2 gInverse = glm::inverse(g);
    const dvec3 a1 = u[1] - u[0], a2 = u[2] - u[0];
    const dvec3 c1 = a1 * gInverse[0][0] + a2 * gInverse[0][1];
    const dvec3 c2 = a1 * gInverse[1][0] + a2 * gInverse[1][1];
    // Spectral norm of the 3x2 matrix [c1 c2]: sqrt of the largest eigenvalue of its Gram matrix.
    for (int i = 0; i < 3; ++i)
        *alongN = std::max(*alongN, std::hypot(glm::dot(c1, u[i]), glm::dot(c2, u[i])));
    const double p11 = glm::dot(c1, c1), p12 = glm::dot(c1, c2), p22 = glm::dot(c2, c2);
    const double half = 0.5 * (p11 + p22);
    const double root = std::sqrt(std::max(0.0, 0.25 * (p11 - p22) * (p11 - p22) + p12 * p12));
    return std::sqrt(half + root);
}

double maxComponent(const vec3& v) { return std::max({double(v.x), double(v.y), double(v.z)}); }

// Phong's normal at a corner (phong.vert): uNMatrix n, normalised unless the mesh's normals are
// already Phong's interpolated ones (a subdivided mesh).
dvec3 cornerNormal(const Mesh& mesh, std::uint32_t vertex, const dmat3& normalMatrix) {
    const dvec3 n = normalMatrix * dvec3(mesh.normals[vertex]);
    if (mesh.normalsAsInterpolated) return n;
    const double length = glm::length(n);
    return length > 0.0 && std::isfinite(length) ? n / length : dvec3(0.0);
}

struct TriangleEye {
    dvec3 p[3];
    dvec3 u[3];
};

// kUnbounded where the triangle's box on screen has more than `maxPixels` pixels.
double pixelCentreBound(const TriangleEye& t, const Frame& frame, double steps, double errorSlope,
                        double maxPixels) {
    dvec2 s[3];
    double w[3];
    for (int i = 0; i < 3; ++i) {
        const dvec4 clip = frame.clipFromEye * dvec4(t.p[i], 1.0);
        if (!(clip.w > 0.0)) return kUnbounded; // crosses the eye plane: clipped, not bounded here
        w[i] = clip.w;
        s[i] = dvec2((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                     (clip.y / clip.w + 1.0) * 0.5 * frame.height);
    }
    const double area =
        (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
    if (!(std::abs(area) > 1e-12)) return 0.0; // no area on screen: no pixel centre inside
    const double x0 = std::max(0.0, std::floor(std::min({s[0].x, s[1].x, s[2].x}) - 1.0));
    const double x1 =
        std::min(double(frame.width), std::ceil(std::max({s[0].x, s[1].x, s[2].x}) + 1.0));
    const double y0 = std::max(0.0, std::floor(std::min({s[0].y, s[1].y, s[2].y}) - 1.0));
    const double y1 =
        std::min(double(frame.height), std::ceil(std::max({s[0].y, s[1].y, s[2].y}) + 1.0));
    if (x1 <= x0 || y1 <= y0) return 0.0; // off screen
    if ((x1 - x0) * (y1 - y0) > maxPixels) return kUnbounded;
    double longestPixels = 0.0, longestEye = 0.0;
    for (int i = 0; i < 3; ++i) {
        longestPixels = std::max(longestPixels, glm::length(s[(i + 1) % 3] - s[i]));
        longestEye = std::max(longestEye, glm::length(t.p[(i + 1) % 3] - t.p[i]));
    }
    const double spare = 1.0 / 64.0; // pixels
    dvec3 corner[3];
    for (int i = 0; i < 3; ++i)
        corner[i] = phongLightWeighting(t.p[i], t.u[i], frame);
    double largest = 0.0;
    for (double y = y0 + 0.5; y < y1; y += 1.0)
        for (double x = x0 + 0.5; x < x1; x += 1.0) {
            // Screen-space barycentrics, each edge's distance in pixels to spare.
            dvec3 lambda;
            bool inside = true;
            for (int i = 0; i < 3; ++i) {
                const dvec2 a = s[(i + 1) % 3], c = s[(i + 2) % 3];
                const double edge = (c.x - a.x) * (y - a.y) - (c.y - a.y) * (x - a.x);
                lambda[i] = edge / area;
                const double edgeLength = glm::length(c - a);
                if (lambda[i] * std::abs(area) < -spare * edgeLength) inside = false;
            }
            if (!inside) continue;
            const dvec3 perspective(lambda[0] / w[0], lambda[1] / w[1], lambda[2] / w[2]);
            const dvec3 bary = perspective / (perspective[0] + perspective[1] + perspective[2]);
            const dvec3 position = t.p[0] * bary[0] + t.p[1] * bary[1] + t.p[2] * bary[2];
            const dvec3 normal = t.u[0] * bary[0] + t.u[1] * bary[1] + t.u[2] * bary[2];
            const dvec3 e =
                glm::abs(phongLightWeighting(position, normal, frame) -
                         (corner[0] * bary[0] + corner[1] * bary[1] + corner[2] * bary[2]));
            largest = std::max({largest, e.x, e.y, e.z});
        }
    const double pixelEye = longestPixels > 0.0 ? longestEye / longestPixels : 0.0;
    return steps * largest + errorSlope * pixelEye / 16.0;
}

constexpr double kTinyPixels = 48.0;  // fewer pixel centres than kSampleGrid's 45 nodes, about
constexpr double kMaxPixels = 4096.0; // beyond: the sampled bound stands

// What the bound needs of the triangle's shape and normals, in eye space.
struct TriangleShape {
    double rho2 = 0.0;
    dvec3 centroid{0.0};
    double toCorner = 0.0;            // from the centroid to the farthest corner
    double rateN = 0.0, alongN = 0.0; // normalRate
    dvec3 normalAtCentroid{0.0};
    double nMax = 0.0;        // the longest corner normal
    double nMin = 0.0;        // the shortest normal over the triangle
    double eyeDistance = 0.0; // from the eye to the triangle
};

TriangleShape triangleShape(const TriangleEye& t) {
    TriangleShape s;
    s.rho2 = rhoSquared(t.p);
    s.centroid = (t.p[0] + t.p[1] + t.p[2]) / 3.0;
    s.toCorner = std::max({glm::length(t.p[0] - s.centroid), glm::length(t.p[1] - s.centroid),
                           glm::length(t.p[2] - s.centroid)});
    s.rateN = normalRate(t.p, t.u, &s.alongN);
    s.normalAtCentroid = (t.u[0] + t.u[1] + t.u[2]) / 3.0;
    s.nMax = std::max({glm::length(t.u[0]), glm::length(t.u[1]), glm::length(t.u[2])});
    s.nMin = distanceToTriangle(dvec3(0.0), t.u);
    s.eyeDistance = distanceToTriangle(dvec3(0.0), t.p);
    return s;
}

TriangleBound unbounded(TriangleBound b) {
    b.diffuse = b.specular = {kUnbounded, kUnbounded, kUnbounded};
    b.flat = b.own = kUnbounded;
    return b;
}

// How fast a light's direction L turns across the triangle (not at all for a directional one).
struct LightRates {
    bool point = false;
    dvec3 lightEye{0.0};
    double rateL = 0.0, curveL = 0.0;

    dvec3 towards(const dvec3& x) const {
        return point ? glm::normalize(lightEye - x) : glm::normalize(lightEye);
    }
};

// Empty where a point light lies on the triangle.
std::optional<LightRates> lightRates(const LightEye& light, const TriangleEye& t) {
    LightRates l;
    l.point = light.position.w != 0.0f;
    l.lightEye = dvec3(light.position);
    if (l.point) {
        const double r = distanceToTriangle(l.lightEye, t.p);
        if (!(r > 0.0)) return std::nullopt;
        l.rateL = 1.0 / r;
        l.curveL = kNormalizeCurvature / (r * r);
    }
    return l;
}

// d = N.L over the triangle: its rates and its range.
struct DotBound {
    double rateD = 0.0, curveD = 0.0;
    double dLow = 0.0, dHigh = 0.0;
    dvec3 lightAtCentroid{0.0};
    double dCentroid = 0.0;
};

DotBound dotBound(const TriangleEye& t, const TriangleShape& s, const LightRates& l) {
    DotBound d;
    // d = N.L, smooth (N linear, L smooth): d' <= |N'| + |N| |L'|, d'' <= 2 |N'| |L'| + |N|
    // |L''|.
    d.rateD = s.rateN + s.nMax * l.rateL;
    d.curveD = 2.0 * s.rateN * l.rateL + s.nMax * l.curveL;
    double dLow = kUnbounded, dHigh = -kUnbounded;
    for (int i = 0; i < 3; ++i) {
        const double corner = glm::dot(t.u[i], l.towards(t.p[i]));
        dLow = std::min(dLow, corner);
        dHigh = std::max(dHigh, corner);
    }
    // d's range: the corners' and the interpolation remainder d'' rho^2 / 2, or the
    // centroid's value and d' times the distance to the farthest corner, whichever is tighter.
    d.lightAtCentroid = l.towards(s.centroid);
    d.dCentroid = glm::dot(s.normalAtCentroid, d.lightAtCentroid);
    d.dLow = std::max(dLow - 0.5 * d.curveD * s.rho2, d.dCentroid - d.rateD * s.toCorner);
    d.dHigh = std::min(dHigh + 0.5 * d.curveD * s.rho2, d.dCentroid + d.rateD * s.toCorner);
    return d;
}

// The diffuse term max(d, 0) times the light's diffuse colour (`diffuse`, in steps).
void addDiffuse(TriangleBound& b, double diffuse, const DotBound& d, double& lipschitz) {
    if (!(d.dHigh > 0.0 && diffuse > 0.0)) return;
    if (d.dLow > 0.0)
        b.diffuse.smooth += 0.5 * diffuse * d.curveD; // max(d, 0) = d throughout
    else
        b.diffuse.kinked += diffuse * d.rateD; // the kink of max(d, 0) inside
    b.diffuse.range += diffuse * (d.dHigh - std::max(d.dLow, 0.0));
    lipschitz += diffuse * d.rateD;
}

// How fast the reflected direction R turns across the triangle.
struct ReflectionRates {
    double rateR = 0.0, curveR = 0.0;
};

// Empty where R can vanish.
std::optional<ReflectionRates> reflectionRates(const TriangleShape& s, const LightRates& l,
                                               const DotBound& d) {
    // R = w / |w|, w = reflect(-L, N) = 2 d N - L; |w|^2 = 1 - 4 d^2 (1 - |N|^2).
    const double dAbs = std::min(s.nMax, std::max(std::abs(d.dLow), std::abs(d.dHigh)));
    const double w2 = 1.0 - 4.0 * dAbs * dAbs * std::max(0.0, 1.0 - s.nMin * s.nMin);
    if (!(w2 > 1e-6)) return std::nullopt; // R can vanish (Phong between opposite normals)
    const double wMin = std::sqrt(w2);
    // w' = 2 (N'.L) N + 2 (N.L) N' + (2 N N^T - I) L'. The first two, for m = N' h: their
    // length is 2 |N| |m| times the square root of the largest eigenvalue of
    // a a^T + b b^T + c (a b^T + b a^T) (a, b the unit N and m, c = a.b), which is 1 + |c|:
    // at most 2 (|N| |N'| + |N . N' h|). The last is at most |L'| (|N| <= 1: the
    // eigenvalues of 2 N N^T - I are 2|N|^2 - 1 and -1).
    const double rateW =
        2.0 * (s.nMax * s.rateN + s.alongN) + std::max(1.0, 2.0 * s.nMax * s.nMax - 1.0) * l.rateL;
    // w'' = 2 d'' N + 4 d' N' - L'' (N'' = 0: N is linear over the triangle).
    const double curveW = 2.0 * d.curveD * s.nMax + 4.0 * d.rateD * s.rateN + l.curveL;
    ReflectionRates r;
    r.rateR = rateW / wMin;
    r.curveR = kNormalizeCurvature * rateW * rateW / w2 + curveW / wMin;
    return r;
}

// tHigh, the cosine of the smallest angle R and V can make over the triangle: V's
// directions form a spherical triangle, within the angle of its farthest corner from the
// centroid's V; R turns at most |R'| per unit of distance from the centroid. Also at most
// the corners' largest t plus the interpolation remainder. Empty where the centroid's R is
// undefined.
std::optional<double> highestCosine(const TriangleEye& t, const TriangleShape& s,
                                    const LightRates& l, const DotBound& d, double rateR,
                                    double curveT) {
    const dvec3 wCentroid = 2.0 * d.dCentroid * s.normalAtCentroid - d.lightAtCentroid;
    if (!(glm::dot(wCentroid, wCentroid) > 0.0)) return std::nullopt;
    const dvec3 rCentroid = glm::normalize(wCentroid), vCentroid = -glm::normalize(s.centroid);
    double spreadV = 0.0, tCorners = -kUnbounded;
    for (int i = 0; i < 3; ++i) {
        const dvec3 v = -glm::normalize(t.p[i]);
        spreadV = std::max(spreadV, std::acos(std::clamp(glm::dot(v, vCentroid), -1.0, 1.0)));
        const dvec3 light = l.towards(t.p[i]);
        const dvec3 w = 2.0 * glm::dot(t.u[i], light) * t.u[i] - light;
        tCorners = std::max(tCorners, glm::dot(glm::normalize(w), v));
    }
    const double apart = std::acos(std::clamp(glm::dot(rCentroid, vCentroid), -1.0, 1.0));
    const double closest = std::max(0.0, apart - spreadV - rateR * s.toCorner);
    return std::min({1.0, std::cos(std::min(closest, 3.14159)), tCorners + 0.5 * curveT * s.rho2});
}

// The specular term max(R.V, 0)^a times the light's specular colour (`specular`, in steps);
// false where no bound holds. `rateV`, `curveV`: how fast V turns across the triangle.
bool addSpecular(TriangleBound& b, const TriangleEye& t, const TriangleShape& s,
                 const LightRates& l, const DotBound& d, double specular, const Frame& frame,
                 double rateV, double curveV, double& lipschitz) {
    const double shininess = frame.shininess;
    // The guard cuts the highlight off inside the triangle: a step no interpolation follows,
    // bounded only by the term's range (both drawings stay between 0 and its largest value).
    const bool guardCuts = frame.specularGuard && !(d.dLow > 0.0);
    if (shininess < 1.0) return false; // pow(t, a < 1): unbounded slope at t = 0
    const std::optional<ReflectionRates> r = reflectionRates(s, l, d);
    if (!r) return false;
    // s = max(R.V, 0)^a, t = R.V = cos(theta). |t'| <= (|R'| + |V'|) sin(theta) (R and V are
    // unit vectors), |t''| <= |R''| + 2 |R'| |V'| + |V''|, and t stays below tHigh: its
    // largest corner value plus its interpolation remainder |t''| rho^2 / 2. Then
    //   s'  = a t^(a-1) t'                      <= a tHigh^(a-1) (|R'| + |V'|)
    //   s'' = a (a-1) t^(a-2) t'^2 + a t^(a-1) t''
    //       <= a min(1, (a-1) tHigh^(a-2)) (|R'| + |V'|)^2 + a tHigh^(a-1) |t''|
    // using (a-1) sin^2 cos^(a-2) <= 1 for a >= 2 (its peak, at sin^2 = 2/a, is below 1).
    const double turn = r->rateR + rateV;
    const double curveT = r->curveR + 2.0 * r->rateR * rateV + curveV;
    const std::optional<double> highest = highestCosine(t, s, l, d, r->rateR, curveT);
    if (!highest) return false;
    const double tHigh = *highest;
    if (!(tHigh > 0.0)) return true; // R.V <= 0 throughout: no specular in the triangle
    if (guardCuts) {
        b.specular.range += specular * std::pow(tHigh, shininess);
        b.specular.smooth = kUnbounded; // at() gives the range
        lipschitz = kUnbounded;
        return true;
    }
    const double rateS = shininess * std::pow(tHigh, shininess - 1.0) * turn;
    lipschitz += specular * rateS;
    b.specular.range += specular * std::pow(tHigh, shininess);
    if (shininess >= 2.0) {
        const double first = std::min(1.0, (shininess - 1.0) * std::pow(tHigh, shininess - 2.0));
        b.specular.smooth += 0.5 * specular * shininess *
                             (first * turn * turn + std::pow(tHigh, shininess - 1.0) * curveT);
    } else {
        b.specular.kinked += specular * rateS; // 1 <= a < 2: s' is bounded, s'' is not at t = 0
    }
    return true;
}

// Every light's diffuse and specular terms added to b, and F's slope over all of them to
// `lipschitz` (for flat's bound); false where no bound holds.
bool addLights(TriangleBound& b, const TriangleEye& t, const TriangleShape& s, const Frame& frame,
               double steps, double& lipschitz) {
    const double rateV = 1.0 / s.eyeDistance,
                 curveV = kNormalizeCurvature / (s.eyeDistance * s.eyeDistance);
    for (const LightEye& light : frame.lights) {
        if (light.spot) return false; // the cone's clamp: not bounded here
        const std::optional<LightRates> l = lightRates(light, t);
        if (!l) return false;
        const DotBound d = dotBound(t, s, *l);
        addDiffuse(b, steps * maxComponent(light.diffuse), d, lipschitz);
        const double specular = steps * maxComponent(light.specular);
        if (!(specular > 0.0)) continue;
        if (frame.specularGuard && !(d.dHigh > 0.0))
            continue; // light behind throughout: no specular
        if (!addSpecular(b, t, s, *l, d, specular, frame, rateV, curveV, lipschitz)) return false;
    }
    return true;
}

// Flat: the colour of the face normal at the centroid (`flat`), against Phong's F, which is
// within lipschitz x |x - centroid| of its value at the centroid.
double flatBound(const TriangleBound& b, const TriangleShape& s, const Frame& frame,
                 const dvec3& flat, double steps, double lipschitz) {
    const dvec3 phong = phongLightWeighting(s.centroid, s.normalAtCentroid, frame);
    const dvec3 gap = glm::abs(phong - flat); // the texel and the clamp to 1 only shrink it
    const double ranges = b.diffuse.range + b.specular.range;
    return steps * std::max({gap.x, gap.y, gap.z}) +
           (std::isfinite(lipschitz) ? std::min(lipschitz * s.toCorner, ranges) : ranges);
}

// The largest |F - I F| (Gouraud) and |F - flat| at the nodes of a kSampleGrid grid over the
// triangle, as lighting weights.
struct GridError {
    double gouraud = 0.0, flat = 0.0;
};

GridError gridError(const TriangleEye& t, const Frame& frame, const dvec3& flat) {
    dvec3 corner[3];
    for (int i = 0; i < 3; ++i)
        corner[i] = phongLightWeighting(t.p[i], t.u[i], frame);
    GridError largest;
    for (int j = 0; j <= kSampleGrid; ++j)
        for (int i = 0; i + j <= kSampleGrid; ++i) {
            const dvec3 bary = dvec3(kSampleGrid - i - j, i, j) / double(kSampleGrid);
            const dvec3 position = t.p[0] * bary[0] + t.p[1] * bary[1] + t.p[2] * bary[2];
            const dvec3 normal = t.u[0] * bary[0] + t.u[1] * bary[1] + t.u[2] * bary[2];
            const dvec3 phongHere = phongLightWeighting(position, normal, frame);
            const dvec3 e = glm::abs(
                phongHere - (corner[0] * bary[0] + corner[1] * bary[1] + corner[2] * bary[2]));
            largest.gouraud = std::max({largest.gouraud, e.x, e.y, e.z});
            const dvec3 f = glm::abs(phongHere - flat);
            largest.flat = std::max({largest.flat, f.x, f.y, f.z});
        }
    return largest;
}

// Gouraud on the triangle as it is, and flat, tightened where the analytic bound is not
// already below `enough`: by the error at a grid's nodes, and at the pixel centres of a
// triangle small on screen.
void tightenBySampling(TriangleBound& b, const TriangleEye& t, const Frame& frame,
                       const dvec3& flat, double steps, double lipschitz, double enough) {
    // F - I F is F minus a linear function, so its own interpolation error on each triangle of
    // a k x k grid is F's there: at most the bound for rho / k. It is therefore at most its
    // largest value at the grid's nodes plus that. Flat likewise: |F - flat| at the nodes plus
    // F's slope times the distance to the nearest node (at most the grid triangles' longest
    // edge).
    b.own = b.gouraud(b.rho);
    const double remainder = b.gouraud(b.rho / kSampleGrid);
    const double longest = std::max(
        {glm::length(t.p[1] - t.p[0]), glm::length(t.p[2] - t.p[1]), glm::length(t.p[0] - t.p[2])});
    const double flatRemainder = lipschitz * longest / kSampleGrid;
    // A triangle a few pixels large (a refined piece) has fewer pixel centres than grid nodes:
    // its pixel centres first (below), the grid only if they do not settle it.
    const bool tiny =
        std::isfinite(b.own) && std::isfinite(lipschitz) && b.own > std::max(0.5, enough);
    if (tiny)
        b.own = std::min(b.own, pixelCentreBound(t, frame, steps, 2.0 * lipschitz, kTinyPixels));
    const bool sampleGouraud =
        std::isfinite(b.own) && b.own > std::max(0.25, enough) && remainder < b.own;
    const bool sampleFlat =
        std::isfinite(b.flat) && b.flat > std::max(0.25, enough) && flatRemainder < b.flat;
    if (sampleGouraud || sampleFlat) {
        const GridError largest = gridError(t, frame, flat);
        if (sampleGouraud) b.own = std::min(b.own, steps * largest.gouraud + remainder);
        if (sampleFlat) b.flat = std::min(b.flat, steps * largest.flat + flatRemainder);
    }
    // What is drawn is the error at pixel centres (shadelab draws one sample a pixel). Where the
    // bound over the whole triangle is still not small and the triangle is small on screen,
    // the error at every pixel centre it can cover, a closed test with 1/64 pixel to spare for
    // the rasteriser's snapped vertices, at the perspective-correct barycentrics GL uses, plus
    // the error's slope over 1/16 pixel for the difference in its arithmetic.
    if (std::isfinite(b.own) && std::isfinite(lipschitz) && b.own > std::max(0.5, enough))
        b.own = std::min(b.own, pixelCentreBound(t, frame, steps, 2.0 * lipschitz, kMaxPixels));
}

TriangleBound boundTriangle(const TriangleEye& t, const dvec3& faceNormalEye, const Frame& frame,
                            double texel, double enough) {
    TriangleBound b;
    const TriangleShape s = triangleShape(t);
    b.rho = std::sqrt(s.rho2);
    const double steps = 255.0 * texel;
    if (!(steps > 0.0)) return b; // black: every drawing is the same
    // A normal that reaches zero inside the triangle leaves the ambient term alone there (the
    // guard of normalize(0)): a step that no interpolation follows.
    if (!(s.nMin > 1e-9) || !(s.eyeDistance > 0.0)) return unbounded(b);
    double lipschitz = 0.0; // of F, all terms, for flat's bound
    if (!addLights(b, t, s, frame, steps, lipschitz)) return unbounded(b);
    const dvec3 flat = phongLightWeighting(s.centroid, faceNormalEye, frame);
    b.flat = flatBound(b, s, frame, flat, steps, lipschitz);
    tightenBySampling(b, t, frame, flat, steps, lipschitz, enough);
    return b;
}

} // namespace

namespace {

// Triangle t of the mesh in eye space, and its corners in model space.
TriangleEye triangleEye(const Mesh& mesh, std::size_t t, const InstanceMatrices& m,
                        dvec3 model[3]) {
    TriangleEye e;
    for (int i = 0; i < 3; ++i) {
        const std::uint32_t v = mesh.indices[3 * t + i];
        model[i] = dvec3(mesh.positions[v]);
        e.p[i] = dvec3(m.eyeFromModel * dvec4(model[i], 1.0));
        e.u[i] = cornerNormal(mesh, v, m.normalEyeFromModel);
    }
    return e;
}

// flat.vert's face normal: normalize(uNMatrix normalize(cross(b - a, c - a))).
dvec3 faceNormalEye(const dvec3 model[3], const dmat3& normalEyeFromModel) {
    const dvec3 faceModel = glm::cross(model[1] - model[0], model[2] - model[0]);
    const dvec3 faceEye = normalEyeFromModel * faceModel;
    const double length = glm::length(faceEye);
    return length > 0.0 ? faceEye / length : dvec3(0.0);
}

} // namespace

std::vector<TriangleBound> boundPieces(const Scene& scene, const Mesh& mesh,
                                       const Instance& instance, const Frame& frame,
                                       const PredictOptions& options, double enough,
                                       const PieceParents& parents) {
    if (mesh.normals.size() != mesh.positions.size())
        throw Error("{}: predicting needs a normal per vertex", mesh.name);
    const InstanceMatrices m = instanceMatrices(frame, instance);
    const double texel = largestTexel(scene, mesh);
    // The negative control bounds the lighting as if the shininess were 2 (the broadest
    // highlight with a bounded second derivative), everywhere.
    Frame lit = frame;
    if (options.ignoreShininess) lit.shininess = 2.0f;
    std::vector<TriangleBound> bounds(mesh.triangleCount());
    inHalves(bounds.size(), options.threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
            if (parents.phong && (*parents.phong)[(*parents.ofPiece)[t]]) continue; // bound 0
            dvec3 model[3];
            const TriangleEye e = triangleEye(mesh, t, m, model);
            if (parents.bounds) {
                const TriangleBound& parent = (*parents.bounds)[(*parents.ofPiece)[t]];
                const double rho = std::sqrt(rhoSquared(e.p));
                const double inherited = parent.gouraud(rho);
                if (inherited < enough) {
                    bounds[t].rho = rho;
                    bounds[t].own = inherited;
                    bounds[t].flat = kUnbounded; // not asked of a piece
                    continue;
                }
            }
            bounds[t] =
                boundTriangle(e, faceNormalEye(model, m.normalEyeFromModel), lit, texel, enough);
        }
    });
    return bounds;
}

std::vector<TriangleBound> boundTriangles(const Scene& scene, const Mesh& mesh,
                                          const Instance& instance, const Frame& frame,
                                          const PredictOptions& options, double enough) {
    return boundPieces(scene, mesh, instance, frame, options, enough, {});
}

double largestTexel(const Scene& scene, const Mesh& mesh) {
    double factor = 1.0;
    if (mesh.material >= 0 && static_cast<std::size_t>(mesh.material) < scene.materials.size())
        factor = maxComponent(vec3(scene.materials[mesh.material].baseColorFactor));
    double colors = 1.0;
    if (!mesh.colors.empty()) {
        colors = 0.0;
        for (const vec4& c : mesh.colors)
            colors = std::max(colors, maxComponent(vec3(c)));
    }
    return std::max(0.0, factor * colors);
}

} // namespace shadelab::choice
