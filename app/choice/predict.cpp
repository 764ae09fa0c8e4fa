#include "choice/predict.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <thread>

#include "core/error.h"
#include "scene/normals.h"
#include "scene/subdivision.h"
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

// The largest colour a texel of the primitive can have: baseColorFactor x texture (<= 1) x COLOR_0.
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

TriangleBound boundTriangle(const TriangleEye& t, const dvec3& faceNormalEye, const Frame& frame,
                            double texel, double enough) {
    TriangleBound b;
    const double rho2 = rhoSquared(t.p);
    b.rho = std::sqrt(rho2);
    const dvec3 centroid = (t.p[0] + t.p[1] + t.p[2]) / 3.0;
    const double toCorner =
        std::max({glm::length(t.p[0] - centroid), glm::length(t.p[1] - centroid),
                  glm::length(t.p[2] - centroid)});
    double alongN = 0.0;
    const double rateN = normalRate(t.p, t.u, &alongN);
    const dvec3 normalAtCentroid = (t.u[0] + t.u[1] + t.u[2]) / 3.0;
    const double nMax = std::max({glm::length(t.u[0]), glm::length(t.u[1]), glm::length(t.u[2])});
    const double nMin = distanceToTriangle(dvec3(0.0), t.u);
    const double eyeDistance = distanceToTriangle(dvec3(0.0), t.p);
    const double steps = 255.0 * texel;
    if (!(steps > 0.0)) return b; // black: every drawing is the same
    const auto unbounded = [&] {
        b.diffuse = b.specular = {kUnbounded, kUnbounded, kUnbounded};
        b.flat = b.own = kUnbounded;
        return b;
    };
    // A normal that reaches zero inside the triangle leaves the ambient term alone there (the
    // guard of normalize(0)): a step that no interpolation follows.
    if (!(nMin > 1e-9) || !(eyeDistance > 0.0)) return unbounded();
    const double rateV = 1.0 / eyeDistance,
                 curveV = kNormalizeCurvature / (eyeDistance * eyeDistance);
    const double shininess = frame.shininess;
    double lipschitz = 0.0; // of F, all terms, for flat's bound
    for (const LightEye& light : frame.lights) {
        if (light.spot) return unbounded(); // the cone's clamp: not bounded here
        const bool point = light.position.w != 0.0f;
        const dvec3 lightEye(light.position);
        double rateL = 0.0, curveL = 0.0;
        if (point) {
            const double r = distanceToTriangle(lightEye, t.p);
            if (!(r > 0.0)) return unbounded();
            rateL = 1.0 / r;
            curveL = kNormalizeCurvature / (r * r);
        }
        // d = N.L, smooth (N linear, L smooth): d' <= |N'| + |N| |L'|, d'' <= 2 |N'| |L'| + |N|
        // |L''|.
        const double rateD = rateN + nMax * rateL, curveD = 2.0 * rateN * rateL + nMax * curveL;
        double dLow = kUnbounded, dHigh = -kUnbounded;
        for (int i = 0; i < 3; ++i) {
            const dvec3 l = point ? glm::normalize(lightEye - t.p[i]) : glm::normalize(lightEye);
            const double d = glm::dot(t.u[i], l);
            dLow = std::min(dLow, d);
            dHigh = std::max(dHigh, d);
        }
        // d's range: the corners' and the interpolation remainder d'' rho^2 / 2, or the
        // centroid's value and d' times the distance to the farthest corner, whichever is tighter.
        const dvec3 lightAtCentroid =
            point ? glm::normalize(lightEye - centroid) : glm::normalize(lightEye);
        const double dCentroid = glm::dot(normalAtCentroid, lightAtCentroid);
        dLow = std::max(dLow - 0.5 * curveD * rho2, dCentroid - rateD * toCorner);
        dHigh = std::min(dHigh + 0.5 * curveD * rho2, dCentroid + rateD * toCorner);
        const double diffuse = steps * maxComponent(light.diffuse);
        if (dHigh > 0.0 && diffuse > 0.0) {
            if (dLow > 0.0)
                b.diffuse.smooth += 0.5 * diffuse * curveD; // max(d, 0) = d throughout
            else
                b.diffuse.kinked += diffuse * rateD; // the kink of max(d, 0) inside
            b.diffuse.range += diffuse * (dHigh - std::max(dLow, 0.0));
            lipschitz += diffuse * rateD;
        }
        const double specular = steps * maxComponent(light.specular);
        if (!(specular > 0.0)) continue;
        if (frame.specularGuard && !(dHigh > 0.0)) continue; // light behind throughout: no specular
        // The guard cuts the highlight off inside the triangle: a step no interpolation follows,
        // bounded only by the term's range (both drawings stay between 0 and its largest value).
        const bool guardCuts = frame.specularGuard && !(dLow > 0.0);
        if (shininess < 1.0) return unbounded(); // pow(t, a < 1): unbounded slope at t = 0
        // R = w / |w|, w = reflect(-L, N) = 2 d N - L; |w|^2 = 1 - 4 d^2 (1 - |N|^2).
        const double dAbs = std::min(nMax, std::max(std::abs(dLow), std::abs(dHigh)));
        const double w2 = 1.0 - 4.0 * dAbs * dAbs * std::max(0.0, 1.0 - nMin * nMin);
        if (!(w2 > 1e-6)) return unbounded(); // R can vanish (Phong between opposite normals)
        const double wMin = std::sqrt(w2);
        // w' = 2 (N'.L) N + 2 (N.L) N' + (2 N N^T - I) L'. The first two, for m = N' h: their
        // length is 2 |N| |m| times the square root of the largest eigenvalue of
        // a a^T + b b^T + c (a b^T + b a^T) (a, b the unit N and m, c = a.b), which is 1 + |c|:
        // at most 2 (|N| |N'| + |N . N' h|). The last is at most |L'| (|N| <= 1: the
        // eigenvalues of 2 N N^T - I are 2|N|^2 - 1 and -1).
        const double rateW =
            2.0 * (nMax * rateN + alongN) + std::max(1.0, 2.0 * nMax * nMax - 1.0) * rateL;
        // w'' = 2 d'' N + 4 d' N' - L'' (N'' = 0: N is linear over the triangle).
        const double curveW = 2.0 * curveD * nMax + 4.0 * rateD * rateN + curveL;
        const double rateR = rateW / wMin;
        const double curveR = kNormalizeCurvature * rateW * rateW / w2 + curveW / wMin;
        // s = max(R.V, 0)^a, t = R.V = cos(theta). |t'| <= (|R'| + |V'|) sin(theta) (R and V are
        // unit vectors), |t''| <= |R''| + 2 |R'| |V'| + |V''|, and t stays below tHigh: its
        // largest corner value plus its interpolation remainder |t''| rho^2 / 2. Then
        //   s'  = a t^(a-1) t'                      <= a tHigh^(a-1) (|R'| + |V'|)
        //   s'' = a (a-1) t^(a-2) t'^2 + a t^(a-1) t''
        //       <= a min(1, (a-1) tHigh^(a-2)) (|R'| + |V'|)^2 + a tHigh^(a-1) |t''|
        // using (a-1) sin^2 cos^(a-2) <= 1 for a >= 2 (its peak, at sin^2 = 2/a, is below 1).
        const double turn = rateR + rateV;
        const double curveT = curveR + 2.0 * rateR * rateV + curveV;
        // tHigh, the cosine of the smallest angle R and V can make over the triangle: V's
        // directions form a spherical triangle, within the angle of its farthest corner from the
        // centroid's V; R turns at most |R'| per unit of distance from the centroid. Also at most
        // the corners' largest t plus the interpolation remainder.
        const dvec3 wCentroid = 2.0 * dCentroid * normalAtCentroid - lightAtCentroid;
        if (!(glm::dot(wCentroid, wCentroid) > 0.0)) return unbounded();
        const dvec3 rCentroid = glm::normalize(wCentroid), vCentroid = -glm::normalize(centroid);
        double spreadV = 0.0, tCorners = -kUnbounded;
        for (int i = 0; i < 3; ++i) {
            const dvec3 v = -glm::normalize(t.p[i]);
            spreadV = std::max(spreadV, std::acos(std::clamp(glm::dot(v, vCentroid), -1.0, 1.0)));
            const dvec3 l = point ? glm::normalize(lightEye - t.p[i]) : glm::normalize(lightEye);
            const dvec3 w = 2.0 * glm::dot(t.u[i], l) * t.u[i] - l;
            tCorners = std::max(tCorners, glm::dot(glm::normalize(w), v));
        }
        const double apart = std::acos(std::clamp(glm::dot(rCentroid, vCentroid), -1.0, 1.0));
        const double closest = std::max(0.0, apart - spreadV - rateR * toCorner);
        const double tHigh =
            std::min({1.0, std::cos(std::min(closest, 3.14159)), tCorners + 0.5 * curveT * rho2});
        if (!(tHigh > 0.0)) continue; // R.V <= 0 throughout: no specular in the triangle
        if (guardCuts) {
            b.specular.range += specular * std::pow(tHigh, shininess);
            b.specular.smooth = kUnbounded; // at() gives the range
            lipschitz = kUnbounded;
            continue;
        }
        const double rateS = shininess * std::pow(tHigh, shininess - 1.0) * turn;
        lipschitz += specular * rateS;
        b.specular.range += specular * std::pow(tHigh, shininess);
        if (shininess >= 2.0) {
            const double first =
                std::min(1.0, (shininess - 1.0) * std::pow(tHigh, shininess - 2.0));
            b.specular.smooth += 0.5 * specular * shininess *
                                 (first * turn * turn + std::pow(tHigh, shininess - 1.0) * curveT);
        } else {
            b.specular.kinked += specular * rateS; // 1 <= a < 2: s' is bounded, s'' is not at t = 0
        }
    }
    // Flat: the colour of the face normal at the centroid, against Phong's F, which is within
    // lipschitz x |x - centroid| of its value at the centroid.
    const dvec3 phong = phongLightWeighting(centroid, normalAtCentroid, frame);
    const dvec3 flat = phongLightWeighting(centroid, faceNormalEye, frame);
    const dvec3 gap = glm::abs(phong - flat); // the texel and the clamp to 1 only shrink it
    const double ranges = b.diffuse.range + b.specular.range;
    b.flat = steps * std::max({gap.x, gap.y, gap.z}) +
             (std::isfinite(lipschitz) ? std::min(lipschitz * toCorner, ranges) : ranges);

    // Gouraud on the triangle as it is. F - I F is F minus a linear function, so its own
    // interpolation error on each triangle of a k x k grid is F's there: at most the bound for
    // rho / k. It is therefore at most its largest value at the grid's nodes plus that. Flat
    // likewise: |F - flat| at the nodes plus F's slope times the distance to the nearest node
    // (at most the grid triangles' longest edge).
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
        dvec3 corner[3];
        for (int i = 0; i < 3; ++i)
            corner[i] = phongLightWeighting(t.p[i], t.u[i], frame);
        double largest = 0.0, largestFlat = 0.0;
        for (int j = 0; j <= kSampleGrid; ++j)
            for (int i = 0; i + j <= kSampleGrid; ++i) {
                const dvec3 bary = dvec3(kSampleGrid - i - j, i, j) / double(kSampleGrid);
                const dvec3 position = t.p[0] * bary[0] + t.p[1] * bary[1] + t.p[2] * bary[2];
                const dvec3 normal = t.u[0] * bary[0] + t.u[1] * bary[1] + t.u[2] * bary[2];
                const dvec3 phongHere = phongLightWeighting(position, normal, frame);
                const dvec3 e = glm::abs(
                    phongHere - (corner[0] * bary[0] + corner[1] * bary[1] + corner[2] * bary[2]));
                largest = std::max({largest, e.x, e.y, e.z});
                const dvec3 f = glm::abs(phongHere - flat);
                largestFlat = std::max({largestFlat, f.x, f.y, f.z});
            }
        if (sampleGouraud) b.own = std::min(b.own, steps * largest + remainder);
        if (sampleFlat) b.flat = std::min(b.flat, steps * largestFlat + flatRemainder);
    }
    // What is drawn is the error at pixel centres (shadelab draws one sample a pixel). Where the
    // bound over the whole triangle is still not small and the triangle is small on screen,
    // the error at every pixel centre it can cover, a closed test with 1/64 pixel to spare for
    // the rasteriser's snapped vertices, at the perspective-correct barycentrics GL uses, plus
    // the error's slope over 1/16 pixel for the difference in its arithmetic.
    if (std::isfinite(b.own) && std::isfinite(lipschitz) && b.own > std::max(0.5, enough))
        b.own = std::min(b.own, pixelCentreBound(t, frame, steps, 2.0 * lipschitz, kMaxPixels));
    return b;
}

} // namespace

namespace {

// A refined piece lies inside its parent, under the same interpolated normal field, so the
// parent's derivative bounds hold on it: its Gouraud bound is at most the parent's terms at the
// piece's own rho. Only pieces that this does not settle are bounded themselves.
struct Parents {
    const std::vector<TriangleBound>* bounds = nullptr;
    const std::vector<std::uint32_t>* ofPiece = nullptr;
    const std::vector<char>* phong =
        nullptr; // parents drawn in Phong: their pieces are Phong's own (bound 0)
};

std::vector<TriangleBound> boundEach(const Scene& scene, const Mesh& mesh, const Instance& instance,
                                     const Frame& frame, const PredictOptions& options,
                                     double enough, const Parents& parents) {
    if (mesh.normals.size() != mesh.positions.size())
        throw Error("{}: predicting needs a normal per vertex", mesh.name);
    const InstanceMatrices m = instanceMatrices(frame, instance);
    const double texel = largestTexel(scene, mesh);
    // The negative control bounds the lighting as if the shininess were 2 (the broadest
    // highlight with a bounded second derivative), everywhere.
    Frame lit = frame;
    if (options.ignoreShininess) lit.shininess = 2.0f;
    std::vector<TriangleBound> bounds(mesh.triangleCount());
    const auto range = [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
            if (parents.phong && (*parents.phong)[(*parents.ofPiece)[t]]) continue; // bound 0
            TriangleEye e;
            dvec3 model[3];
            for (int i = 0; i < 3; ++i) {
                const std::uint32_t v = mesh.indices[3 * t + i];
                model[i] = dvec3(mesh.positions[v]);
                e.p[i] = dvec3(m.eyeFromModel * dvec4(model[i], 1.0));
                e.u[i] = cornerNormal(mesh, v, m.normalEyeFromModel);
            }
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
            // flat.vert's face normal: normalize(uNMatrix normalize(cross(b - a, c - a))).
            const dvec3 faceModel = glm::cross(model[1] - model[0], model[2] - model[0]);
            const dvec3 faceEye = m.normalEyeFromModel * faceModel;
            const double length = glm::length(faceEye);
            bounds[t] =
                boundTriangle(e, length > 0.0 ? faceEye / length : dvec3(0.0), lit, texel, enough);
        }
    };
    // Two halves on two threads when there is enough to share (each triangle is independent).
    const std::size_t n = bounds.size();
    if (n < 2048 || options.threads < 2 || std::thread::hardware_concurrency() < 2) {
        range(0, n);
    } else {
        std::exception_ptr failure;
        std::thread other([&] {
            try {
                range(n / 2, n);
            } catch (...) {
                failure = std::current_exception();
            }
        });
        try {
            range(0, n / 2);
        } catch (...) {
            other.join();
            throw;
        }
        other.join();
        if (failure) std::rethrow_exception(failure);
    }
    return bounds;
}

} // namespace

std::vector<TriangleBound> boundTriangles(const Scene& scene, const Mesh& mesh,
                                          const Instance& instance, const Frame& frame,
                                          const PredictOptions& options, double enough) {
    return boundEach(scene, mesh, instance, frame, options, enough, {});
}

namespace {
// Each triangle's front-facing window area in pixels (both faces when double-sided; nothing
// where it crosses the eye plane).
std::vector<double> windowAreas(const Scene& scene, const Mesh& mesh, const Instance& instance,
                                const Frame& frame) {
    const bool doubleSided = mesh.material >= 0 &&
                             static_cast<std::size_t>(mesh.material) < scene.materials.size() &&
                             scene.materials[mesh.material].doubleSided;
    std::vector<double> areas = windowAreas2(mesh, instance, frame);
    for (double& a : areas)
        a = a > 0.0 || (doubleSided && a < 0.0) ? 0.5 * std::abs(a) : 0.0; // NaN: 0
    return areas;
}

std::size_t pixelsOf(const std::vector<double>& areas, const Frame& frame) {
    double area = 0.0;
    for (double a : areas)
        area += a;
    const double image = static_cast<double>(frame.width) * frame.height;
    return static_cast<std::size_t>(std::min(area, image));
}
} // namespace

std::size_t predictedPixels(const Scene& scene, const Mesh& mesh, const Instance& instance,
                            const Frame& frame) {
    return pixelsOf(windowAreas(scene, mesh, instance, frame), frame);
}

ModelBox modelBox(const Mesh& mesh) {
    ModelBox box;
    if (mesh.positions.empty()) return box;
    box.empty = false;
    box.low = box.high = dvec3(mesh.positions[0]);
    box.vertexRuns = vertexShaderRuns(mesh.indices);
    for (const vec3& p : mesh.positions) {
        box.low = glm::min(box.low, dvec3(p));
        box.high = glm::max(box.high, dvec3(p));
    }
    return box;
}

std::size_t boxPixels(const ModelBox& box, const Instance& instance, const Frame& frame) {
    const std::size_t image =
        static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
    if (box.empty) return 0;
    const dvec3 low = box.low, high = box.high;
    const dmat4 clipFromModel = frame.clipFromEye * instanceMatrices(frame, instance).eyeFromModel;
    dvec2 lo(kUnbounded), hi(-kUnbounded);
    for (int corner = 0; corner < 8; ++corner) {
        const dvec3 p((corner & 1) ? high.x : low.x, (corner & 2) ? high.y : low.y,
                      (corner & 4) ? high.z : low.z);
        const dvec4 clip = clipFromModel * dvec4(p, 1.0);
        if (!(clip.w > 0.0)) return image;
        const dvec2 s((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                      (clip.y / clip.w + 1.0) * 0.5 * frame.height);
        lo = glm::min(lo, s);
        hi = glm::max(hi, s);
    }
    const double w = std::clamp(std::ceil(hi.x) + 1.0, 0.0, double(frame.width)) -
                     std::clamp(std::floor(lo.x) - 1.0, 0.0, double(frame.width));
    const double h = std::clamp(std::ceil(hi.y) + 1.0, 0.0, double(frame.height)) -
                     std::clamp(std::floor(lo.y) - 1.0, 0.0, double(frame.height));
    return static_cast<std::size_t>(std::max(0.0, w) * std::max(0.0, h));
}

bool phongCheapestUpTo(const Scene& scene, const Mesh& mesh, const Frame& frame,
                       const ModelBox& box, std::size_t pixels, const CostModel& cost) {
    // The modes differ only in their own terms (draw, vertices, blocks and halves shaded), each
    // linear in the counts: Phong is cheapest at every count the primitive can reach (none to
    // `pixels` blocks and halves: each shaded has a pixel inside) when it is at both ends.
    const double triangles = static_cast<double>(mesh.triangleCount());
    const auto ms = [&](ShadingMode mode, double shaded) {
        DrawShape shape = drawShape(scene, mesh, frame, mode);
        shape.work.draws = 1.0;
        shape.work.vertices = mode == ShadingMode::Flat ? 3.0 * triangles : box.vertexRuns;
        shape.work.blocks = shaded;
        shape.work.halves = shaded;
        return cost.drawMs(shape);
    };
    for (const double shaded : {0.0, static_cast<double>(pixels)}) {
        const double phong = ms(ShadingMode::Phong, shaded);
        if (ms(ShadingMode::Flat, shaded) < phong || ms(ShadingMode::Gouraud, shaded) < phong)
            return false;
    }
    return true;
}

namespace {
constexpr double kRunsPerPiece = 0.7;

// A triangle's bounding-box width plus height in the window (what its blocks and tiles grow with).
double windowSpan(const std::array<dvec2, 3>& corners) {
    const dvec2 low = glm::min(corners[0], glm::min(corners[1], corners[2]));
    const dvec2 high = glm::max(corners[0], glm::max(corners[1], corners[2]));
    const double span = (high.x - low.x) + (high.y - low.y);
    return std::isfinite(span) ? span : 0.0;
}

// A triangle's work cut evenly into level^2 compact pieces (the vertex shader runs about 0.7
// times a piece in the cut meshes of the bench's scenes, vertexShaderRuns), from its work whole:
// the pixels stay, the set-ups multiply, and the blocks grow with the pieces' edges (draw_work.h's
// expectation per piece, summed).
DrawWork evenCut(const DrawWork& whole, double span, int level) {
    const double l = level, pieces = l * l;
    DrawWork w;
    w.vertices = kRunsPerPiece * pieces;
    w.triangles = pieces;
    w.rasterised = whole.rasterised * pieces;
    if (whole.rasterised == 0.0) return w;
    w.pixels = whole.pixels;
    w.tiles = (whole.pixels + kTileSize * l * span) / (kTileSize * kTileSize) + pieces;
    constexpr double reach = kBlockSize - 1.0;
    w.blocks = std::min((whole.pixels + reach * l * span + reach * reach * pieces) /
                            (kBlockSize * kBlockSize),
                        whole.pixels);
    return w;
}
} // namespace

Prediction predictDrawing(const Scene& scene, std::size_t instanceIndex, const Frame& phongFrame,
                          int budget, const CostModel& cost, const PredictOptions& options) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& given = scene.meshes.at(instance.mesh);
    const std::size_t triangles = given.triangleCount();
    const bool doubleSided = scene.materialOf(given).doubleSided;
    // What a draw of these counts costs in a mode, with the primitive's shaders (lights, texture).
    const auto msOf = [&](ShadingMode mode, const DrawWork& work) {
        DrawShape shape = drawShape(scene, given, phongFrame, mode);
        shape.work = work;
        return cost.drawMs(shape);
    };
    Prediction p;
    Candidate phong;
    phong.drawing = {ShadingMode::Phong, {}};
    phong.triangles = triangles;
    phong.largest = -1;
    phong.bound = 0.0;
    phong.withinBudget = true;
    // Where flat and Gouraud, with the mesh's own triangles, cost more than Phong at every
    // pixel count the primitive can cover (its bounding box on screen), Phong is the choice
    // and there is nothing to bound: a fine mesh, whose vertices cost more than Phong's
    // fragments save (sphere:1024 at 800x600: Gouraud 87 ms, Phong 70 ms in docs/trade/bench.json).
    const ModelBox box = modelBox(given);
    const std::size_t most = boxPixels(box, instance, phongFrame);
    if (phongCheapestUpTo(scene, given, phongFrame, box, most, cost)) {
        p.pixels = most;
        phong.costMs = msOf(ShadingMode::Phong,
                            meshWork(given, instance, phongFrame, doubleSided, ShadingMode::Phong));
        p.candidates = {phong};
        return p;
    }
    // The mesh's work as it is, summed over its triangles (the positions are the given mesh's),
    // and the front faces' screen area (both faces when double-sided), at most the image's.
    const WindowTriangles window = windowTriangles(given, instance, phongFrame, doubleSided);
    DrawWork ownSum;
    double area = 0.0;
    ownSum.triangles = static_cast<double>(triangles);
    for (std::size_t t = 0; t < triangles; ++t)
        if (window.drawn[t]) {
            ownSum += window.work(t, phongFrame.width, phongFrame.height);
            const std::array<dvec2, 3> c = window.corners(t);
            area += 0.5 * std::abs((c[1].x - c[0].x) * (c[2].y - c[0].y) -
                                   (c[2].x - c[0].x) * (c[1].y - c[0].y));
        }
    const auto wholeWork = [&](ShadingMode mode) {
        DrawWork w = ownSum;
        w.draws = 1.0;
        w.vertices =
            mode == ShadingMode::Flat ? 3.0 * static_cast<double>(triangles) : box.vertexRuns;
        return w;
    };
    p.pixels = static_cast<std::size_t>(
        std::min(area, static_cast<double>(phongFrame.width) * phongFrame.height));
    phong.costMs = msOf(ShadingMode::Phong, wholeWork(ShadingMode::Phong));
    // Nothing to bound where flat and Gouraud as they are do not beat Phong by the margin: a
    // cut only adds to Gouraud's work (the pixels stay, the pieces' set-ups and edges add), so
    // no candidate can. The counts are a pass over the window, far less than the bound's.
    if (!(msOf(ShadingMode::Flat, wholeWork(ShadingMode::Flat)) <=
          (1.0 - kPhongMargin) * phong.costMs) &&
        !(msOf(ShadingMode::Gouraud, wholeWork(ShadingMode::Gouraud)) <=
          (1.0 - kPhongMargin) * phong.costMs)) {
        p.candidates = {phong};
        return p;
    }
    // Within budget: bound < E (then rounding keeps every pixel within E), less 1/64 step for
    // the GPU's float arithmetic. A triangle's bound is tightened (sampled) only where the
    // analytic one is not already within.
    const double within = budget - 1.0 / 64.0;
    const Mesh mesh = given.normalsAsInterpolated ? given : withNormals(given, phongFrame.normals);
    // Each triangle's work as it is and its window span, for the cuts.
    std::vector<DrawWork> own(triangles);
    std::vector<double> span(triangles, 0.0);
    for (std::size_t t = 0; t < triangles; ++t) {
        own[t].triangles = 1.0;
        if (window.drawn[t]) {
            own[t] += window.work(t, phongFrame.width, phongFrame.height);
            span[t] = windowSpan(window.corners(t));
        }
    }
    const std::vector<TriangleBound> bounds =
        boundTriangles(scene, mesh, instance, phongFrame, options, within);
    const auto add = [&](DrawingChoice drawing, std::size_t count, double bound) {
        Candidate c;
        c.drawing = std::move(drawing);
        c.triangles = count;
        c.largest = -1;
        c.bound = bound;
        c.costMs = msOf(c.drawing.mode, wholeWork(c.drawing.mode));
        c.withinBudget = budget > 0 && bound < within;
        p.candidates.push_back(std::move(c));
    };
    double flatBound = 0.0, gouraudBound = 0.0;
    for (const TriangleBound& b : bounds) {
        flatBound = std::max(flatBound, b.flat);
        gouraudBound = std::max(gouraudBound, b.own);
    }
    add({ShadingMode::Flat, {}}, triangles, flatBound);
    add({ShadingMode::Gouraud, {}}, triangles, gouraudBound);

    // Refined Gouraud: each triangle cut so that its pieces' bound is within budget, if that
    // can cost less than the cheapest drawing within budget so far.
    double bestMs = (1.0 - kPhongMargin) * phong.costMs; // what a cut must beat (candidate.h)
    for (const Candidate& c : p.candidates)
        if (c.withinBudget) bestMs = std::min(bestMs, c.costMs);
    if (budget > 0 && !p.candidates[1].withinBudget && p.candidates[1].costMs < bestMs) {
        // From the mesh as it is, each triangle over budget is cut by the factor its bound asks
        // for: Gouraud's error shrinks with the square of the pieces' size where the lighting is
        // smooth (linearly across a kink, which the next round catches), so a bound b wants the
        // level times sqrt(b / target), with a margin; at least 1.25 times (a level more), at
        // most 4 times a round, 2 times where the bound is infinite. The oracle doubles; the
        // finer steps keep a neighbour, whose shared edges follow the finer side, from being cut
        // further than it needs.
        const double target = 0.85 * within;
        const auto finerLevel = [&](int level, double b) {
            const double factor =
                std::isfinite(b) ? std::clamp(std::sqrt(b / target), 1.25, 4.0) : 2.0;
            return std::min(kMaxSubdivisionLevel,
                            std::max(level + 1, static_cast<int>(std::ceil(level * factor))));
        };
        // A triangle is drawn in Phong instead (a mixed drawing) where Gouraud on its pieces
        // would cost more than Phong on it whole: its next level passes the last at which the
        // cost model's even cut is cheaper, or it stays over budget at the finest level (around
        // a zero normal), or, once cut, its pieces as drawn cost more (the fans of a contour
        // kept whole are slivers: their blocks, not their area, are what they cost).
        const auto phongOn = [&](std::size_t t) {
            DrawWork w = own[t];
            w.vertices = kRunsPerPiece;
            return msOf(ShadingMode::Phong, w);
        };
        const auto breakEven = [&](std::size_t t) {
            const double limit = phongOn(t);
            int level = 0;
            for (int l = 1; l <= kMaxSubdivisionLevel; ++l) {
                if (!(msOf(ShadingMode::Gouraud, evenCut(own[t], span[t], l)) < limit)) break;
                level = l;
            }
            return level;
        };
        std::vector<int> levels(triangles, 1);
        std::vector<char> inPhong(triangles, 0);
        const auto refineOrPhong = [&](std::size_t t, double b) {
            const int next = finerLevel(levels[t], b);
            if (next > breakEven(t) || (levels[t] == kMaxSubdivisionLevel)) {
                inPhong[t] = 1;
                levels[t] = 1; // its edges still follow its neighbours' cuts
            } else {
                levels[t] = next;
            }
        };
        // What the drawing costs with these levels, cut evenly: its Gouraud and Phong draws.
        const auto estimate = [&] {
            DrawWork gouraud, phongPart;
            for (std::size_t t = 0; t < triangles; ++t) {
                if (inPhong[t]) {
                    phongPart += own[t];
                    phongPart.vertices += kRunsPerPiece;
                } else {
                    gouraud += evenCut(own[t], span[t], levels[t]);
                }
            }
            gouraud.draws = 1.0;
            phongPart.draws = phongPart.triangles > 0.0 ? 1.0 : 0.0;
            return msOf(ShadingMode::Gouraud, gouraud) + msOf(ShadingMode::Phong, phongPart);
        };
        for (std::size_t t = 0; t < triangles; ++t)
            if (!(bounds[t].own < within)) refineOrPhong(t, bounds[t].own);
        // The pieces of the cut mesh are triangles Gouraud draws: each gets its own bound (its
        // corners carry Phong's interpolated normals), tighter than its parent's; a parent with
        // a piece over budget is cut more finely (or drawn in Phong), and the cut is bounded again.
        const dmat3 normalMatrix = instanceMatrices(phongFrame, instance).normalEyeFromModel;
        const std::vector<char> facing =
            windowFacing(mesh, instance, phongFrame); // as withChoices cuts it
        for (int round = 0; round < 16; ++round) {
            std::size_t gouraudLeft = 0, estimateTriangles = 0;
            for (std::size_t t = 0; t < triangles; ++t) {
                gouraudLeft += !inPhong[t];
                estimateTriangles +=
                    static_cast<std::size_t>(levels[t]) * static_cast<std::size_t>(levels[t]);
            }
            if (gouraudLeft == 0 || !(estimate() < bestMs) ||
                estimateTriangles > kMaxSubdividedTriangles / 2)
                break;
            const Subdivided cut =
                subdivide(mesh, levels, normalMatrix, samplesTexture(scene, mesh), facing);
            const std::vector<TriangleBound> pieces =
                boundEach(scene, cut.mesh, instance, phongFrame, options, within,
                          {&bounds, &cut.parentTriangle, &inPhong});
            double bound = 0.0;
            std::vector<double> worst(triangles, 0.0); // each Gouraud parent's worst piece
            for (std::size_t piece = 0; piece < pieces.size(); ++piece) {
                const std::uint32_t parent = cut.parentTriangle[piece];
                if (inPhong[parent]) continue;
                const double e = std::isnan(pieces[piece].own) ? kUnbounded : pieces[piece].own;
                bound = std::max(bound, e);
                worst[parent] = std::max(worst[parent], e);
            }
            if (bound < within) {
                // The pieces as cut, priced as drawn: a parent whose pieces cost more in Gouraud
                // than the parent whole in Phong goes to Phong, and the cut is made again.
                const WindowTriangles cutWindow =
                    windowTriangles(cut.mesh, instance, phongFrame, doubleSided);
                std::vector<DrawWork> parentPieces(triangles);
                DrawWork gouraudPart, phongPart;
                std::vector<std::uint32_t> gouraudIndices,
                    phongIndices; // the two parts' index lists
                for (std::size_t piece = 0; piece < cut.parentTriangle.size(); ++piece) {
                    const std::uint32_t parent = cut.parentTriangle[piece];
                    DrawWork w;
                    w.triangles = 1.0;
                    w += cutWindow.work(piece, phongFrame.width, phongFrame.height);
                    parentPieces[parent] += w;
                    (inPhong[parent] ? phongPart : gouraudPart) += w;
                    std::vector<std::uint32_t>& into =
                        inPhong[parent] ? phongIndices : gouraudIndices;
                    into.insert(into.end(), cut.mesh.indices.begin() + 3 * piece,
                                cut.mesh.indices.begin() + 3 * piece + 3);
                }
                bool moved = false;
                for (std::size_t t = 0; t < triangles; ++t) {
                    if (inPhong[t]) continue;
                    DrawWork w = parentPieces[t];
                    w.vertices = kRunsPerPiece * w.triangles;
                    if (msOf(ShadingMode::Gouraud, w) > phongOn(t)) {
                        inPhong[t] = 1;
                        levels[t] = 1;
                        moved = true;
                    }
                }
                if (moved) continue;
                // The vertex shader's runs over each part as drawn: a mixed drawing's parts keep
                // only their own vertices, numbered by first use (withChoices).
                const auto renumbered = [&](std::vector<std::uint32_t> indices) {
                    std::vector<std::uint32_t> first(cut.mesh.positions.size(), ~std::uint32_t{0});
                    std::uint32_t next = 0;
                    for (std::uint32_t& v : indices) {
                        if (first[v] == ~std::uint32_t{0}) first[v] = next++;
                        v = first[v];
                    }
                    return indices;
                };
                const bool mixed = !phongIndices.empty();
                gouraudPart.vertices = vertexShaderRuns(
                    mixed ? renumbered(std::move(gouraudIndices)) : gouraudIndices);
                phongPart.vertices =
                    mixed ? vertexShaderRuns(renumbered(std::move(phongIndices))) : 0.0;
                gouraudPart.draws = 1.0;
                phongPart.draws = phongPart.triangles > 0.0 ? 1.0 : 0.0;
                DrawingChoice drawing{ShadingMode::Gouraud, levels, {}, true};
                if (std::find(inPhong.begin(), inPhong.end(), 1) != inPhong.end())
                    drawing.phong = inPhong;
                Candidate c;
                c.drawing = std::move(drawing);
                c.triangles = cut.mesh.triangleCount();
                c.largest = -1;
                c.bound = bound;
                c.costMs =
                    msOf(ShadingMode::Gouraud, gouraudPart) + msOf(ShadingMode::Phong, phongPart);
                c.withinBudget = true;
                p.candidates.push_back(std::move(c));
                break;
            }
            for (std::size_t t = 0; t < triangles; ++t)
                if (!inPhong[t] && !(worst[t] < within)) refineOrPhong(t, worst[t]);
        }
    }
    p.candidates.push_back(phong);
    p.chosen = chooseCandidate(p.candidates); // never dearer than Phong by the model
    return p;
}

} // namespace shadelab::choice
