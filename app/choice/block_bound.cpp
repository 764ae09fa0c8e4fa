#include "choice/block_bound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "choice/eye_mesh.h"
#include "choice/light_terms.h"
#include "core/in_halves.h"
#include "shading/drawing_choice.h"

namespace shadelab::choice {
namespace {

// A block's two surfaces compared at the same chart point, model space: the unit normals'
// largest angle phi0 and the surfaces' largest distance G.
struct BlockGap {
    bool valid = false;
    double phi0 = kNoBound, gap = kNoBound;
    // The part of the surfaces' gap across the normal m of the block's centre vertex, and how far
    // the block's normals turn from m.
    double across = kNoBound, spread = kNoBound;
};

using ChartPoint = dvec2; // (row, column)

// The points of the overlay of a block's coarse triangles on its cells where the differences
// peak: every fine vertex of the block, and where a fan edge crosses a fine edge (a row, a
// column or a diagonal r + c = k of the chart).
std::vector<ChartPoint> overlayPoints(const std::vector<ChartTriangle>& triangles, int r0, int c0,
                                      int s) {
    std::vector<ChartPoint> points;
    for (int r = r0; r <= r0 + s; ++r)
        for (int c = c0; c <= c0 + s; ++c)
            points.push_back(ChartPoint(r, c));
    if (triangles.size() <= 2) return points; // the corner triangles follow fine diagonals
    for (const ChartTriangle& t : triangles) {
        const ChartPoint from(t[0][0], t[0][1]), to(t[1][0], t[1][1]); // centre -> outline
        const auto crossings = [&](double a, double b) {
            if (a == b) return;
            for (double k = std::ceil(std::min(a, b)); k <= std::max(a, b); k += 1.0) {
                const double u = (k - a) / (b - a);
                if (u > 0.0 && u < 1.0) points.push_back(from + u * (to - from));
            }
        };
        crossings(from.x, to.x);
        crossings(from.y, to.y);
        crossings(from.x + from.y, to.x + to.y);
    }
    return points;
}

// The barycentrics of `q` in the chart triangle `t`, or none outside it.
std::optional<dvec3> inTriangle(const ChartTriangle& t, const ChartPoint& q) {
    const ChartPoint a(t[0][0], t[0][1]), b(t[1][0], t[1][1]), c(t[2][0], t[2][1]);
    const auto cross = [](const ChartPoint& u, const ChartPoint& v) {
        return u.x * v.y - u.y * v.x;
    };
    const double area = cross(b - a, c - a);
    const double wb = cross(q - a, c - a) / area, wc = cross(b - a, q - a) / area;
    const double wa = 1.0 - wb - wc;
    constexpr double e = -1e-9;
    if (wa < e || wb < e || wc < e) return std::nullopt;
    return dvec3(wa, wb, wc);
}

struct Blend {
    dvec3 position, normal;
};

// The fine mesh at chart point q of block (r0, c0, s): its cell's triangle there.
Blend fineAt(const MeshCharts& m, const GridChart& g, const ChartPoint& q, int r0, int c0, int s) {
    const int r = std::clamp(static_cast<int>(std::floor(q.x)), r0, r0 + s - 1);
    const int c = std::clamp(static_cast<int>(std::floor(q.y)), c0, c0 + s - 1);
    const double fr = q.x - r, fc = q.y - c;
    std::array<std::uint32_t, 3> v;
    dvec3 w;
    if (fr + fc <= 1.0) {
        v = {g.vertex(r, c), g.vertex(r + 1, c), g.vertex(r, c + 1)};
        w = dvec3(1.0 - fr - fc, fr, fc);
    } else {
        v = {g.vertex(r, c + 1), g.vertex(r + 1, c), g.vertex(r + 1, c + 1)};
        w = dvec3(1.0 - fr, 1.0 - fc, fr + fc - 1.0);
    }
    Blend b{dvec3(0.0), dvec3(0.0)};
    for (int i = 0; i < 3; ++i) {
        b.position += w[i] * dvec3(m.position[v[i]]);
        b.normal += w[i] * dvec3(m.normal[v[i]]);
    }
    return b;
}

BlockGap blockGap(const MeshCharts& m, std::size_t chart, int r0, int c0, int s,
                  const std::vector<ChartTriangle>& triangles) {
    const GridChart& g = m.charts.charts[chart];
    BlockGap out;
    const auto normalAt = [&](const std::array<int, 2>& rc) {
        return dvec3(m.normal[g.vertex(rc[0], rc[1])]);
    };
    double shortest = kNoBound;
    for (const ChartTriangle& t : triangles)
        shortest =
            std::min(shortest, shortestBlend({normalAt(t[0]), normalAt(t[1]), normalAt(t[2])}));
    if (!(shortest > 0.5)) return out;
    // m: the centre vertex's normal; every normal of either drawing lies within `spread` of it
    // (a blend of normals lies in their cone).
    const dvec3 centreNormal = glm::normalize(dvec3(m.normal[g.vertex(r0 + s / 2, c0 + s / 2)]));
    LargestAngle spreadAngle;
    for (int r = r0; r <= r0 + s; ++r)
        for (int c = c0; c <= c0 + s; ++c)
            spreadAngle.add(dvec3(m.normal[g.vertex(r, c)]), centreNormal);
    const double spread = spreadAngle.radians();
    LargestAngle angle;
    double gap = 0.0, across = 0.0;
    for (const ChartPoint& q : overlayPoints(triangles, r0, c0, s)) {
        std::optional<dvec3> w;
        const ChartTriangle* in = nullptr;
        for (const ChartTriangle& t : triangles)
            if ((w = inTriangle(t, q))) {
                in = &t;
                break;
            }
        if (!in) return out; // not inside the block's triangles: no bound
        Blend coarse{dvec3(0.0), dvec3(0.0)};
        for (int i = 0; i < 3; ++i) {
            const std::uint32_t v = g.vertex((*in)[i][0], (*in)[i][1]);
            coarse.position += (*w)[i] * dvec3(m.position[v]);
            coarse.normal += (*w)[i] * dvec3(m.normal[v]);
        }
        const Blend fine = fineAt(m, g, q, r0, c0, s);
        angle.add(coarse.normal, glm::normalize(fine.normal));
        const dvec3 d = fine.position - coarse.position;
        gap = std::max(gap, glm::length(d));
        across = std::max(across, glm::length(d - glm::dot(d, centreNormal) * centreNormal));
    }
    out.valid = true;
    // Between the overlay's vertices both unit normals move along arcs of at most 2 spread; the
    // normalised blend strays from an even pace along its arc by at most 0.016 of the arc cubed
    // (measured over arcs up to 0.6 radians), so (2 spread)^3 / 8 covers both with room.
    out.phi0 = angle.radians() + std::pow(2.0 * spread, 3.0) / 8.0;
    out.gap = gap;
    out.across = across;
    out.spread = spread;
    return out;
}

} // namespace

// Whether the instance's eyeFromModel is a rotation times a scale (angles kept, lengths scaled).
std::optional<double> similarityScale(const dmat4& eyeFromModel) {
    const dmat3 m(eyeFromModel);
    const dmat3 mtm = glm::transpose(m) * m;
    const double s2 = (mtm[0][0] + mtm[1][1] + mtm[2][2]) / 3.0;
    if (!(s2 > 0.0) || !std::isfinite(s2)) return std::nullopt;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::abs(mtm[i][j] - (i == j ? s2 : 0.0)) > 1e-9 * s2) return std::nullopt;
    return std::sqrt(s2);
}

namespace {

// Whether cell (r, c) of the chart, or the cell a wrapping chart puts there, faces the eye; a
// cell past a border that does not wrap is not asked.
bool facesAt(const std::vector<std::vector<char>>& cells, const GridChart& g, std::size_t chart,
             int r, int c) {
    const std::optional<std::size_t> cell = g.cell(r, c);
    return !cell || cells[chart][*cell] != 0;
}

// Whether every cell of the block and of the ring around it is in `cells` (front or back).
bool allAround(const std::vector<std::vector<char>>& cells, const GridChart& g, std::size_t chart,
               int r0, int c0, int s) {
    for (int r = r0 - 1; r <= r0 + s; ++r)
        for (int c = c0 - 1; c <= c0 + s; ++c)
            if (!facesAt(cells, g, chart, r, c)) return false;
    return true;
}

// A coarse triangle in eye space: its corners, and its normal towards its front (not unit).
struct EyeTriangle {
    std::array<dvec3, 3> corners;
    dvec3 face;
};

EyeTriangle eyeTriangle(const View& view, const GridChart& g, const ChartTriangle& t) {
    EyeTriangle e;
    for (int i = 0; i < 3; ++i)
        e.corners[i] = dvec3(view.positionEye[g.vertex(t[i][0], t[i][1])]);
    e.face = glm::cross(e.corners[1] - e.corners[0], e.corners[2] - e.corners[0]);
    if (view.mirrored) e.face = -e.face;
    return e;
}

// Whether every coarse triangle faces away from the eye (its plane's side, the same at every
// point of it): culled, as the block's cells are.
bool allFaceAway(const View& view, const GridChart& g, const std::vector<ChartTriangle>& tris) {
    for (const ChartTriangle& t : tris) {
        const EyeTriangle e = eyeTriangle(view, g, t);
        if (!(glm::dot(e.face, -e.corners[0]) < 0.0)) return false;
    }
    return true;
}

double turnAround(const MeshCharts& m, const GridChart& g, std::size_t chart, int r0, int c0,
                  int s) {
    double turn = 0.0;
    for (int r = r0 - 1; r <= r0 + s; ++r)
        for (int c = c0 - 1; c <= c0 + s; ++c)
            if (const std::optional<std::size_t> cell = g.cell(r, c))
                turn = std::max(turn, m.cellTurn[chart][*cell]);
    return turn;
}

// The coarse triangles in eye space: all facing the eye, and the least cosine of the angle
// between a ray to a corner and the triangle's normal (0 where one faces away).
double leastCosine(const View& view, const GridChart& g, const std::vector<ChartTriangle>& tris) {
    double least = 1.0;
    for (const ChartTriangle& t : tris) {
        const EyeTriangle e = eyeTriangle(view, g, t);
        const double length = glm::length(e.face);
        if (!(length > 0.0)) return 0.0;
        for (const dvec3& corner : e.corners)
            least = std::min(least, glm::dot(e.face / length, -glm::normalize(corner)));
    }
    return std::max(least, 0.0);
}

// How far apart the ray's two hits are and how far the normals at them differ (the header's
// first three steps): phi, and the run from x_c to x_f; none where a contour is in or next to
// the block (why: Contour).
std::optional<RayReach> rayReach(const MeshCharts& m, const View& view, std::size_t chart, int r0,
                                 int c0, int s, const std::vector<ChartTriangle>& tris,
                                 const BlockGap& gap, const PredictOptions& options, Kept& why) {
    const GridChart& g = m.charts.charts[chart];
    // The negative control takes every ray head-on, blind to a contour inside the block and to
    // how far the silhouette moves.
    why = Kept::Contour;
    if (!options.ignoreContours && !allAround(view.cellFront, g, chart, r0, c0, s))
        return std::nullopt;
    const double cosine = options.ignoreContours ? 1.0 : leastCosine(view, g, tris);
    if (!(cosine > 0.0)) return std::nullopt;
    why = Kept::Budget;
    RayReach reach;
    const double gapEye = gap.gap * view.scale;
    reach.run = gapEye / cosine;
    const double turn = turnAround(m, g, chart, r0, c0, s) / view.scale;
    // How far along the mesh x_f lies from the mesh's point at q: the gap's part across m, the
    // rest of the gap tilted by at most the spread, and the ray's run across m (its sine to the
    // coarse triangle, plus the spread between that triangle and m).
    const double sine = std::sqrt(std::max(0.0, 1.0 - cosine * cosine));
    const double along =
        gap.across * view.scale + gap.spread * gapEye + reach.run * (sine + gap.spread);
    reach.phi = gap.phi0 + turn * along;
    return reach;
}

// The block around its centre vertex, eye space.
SurfaceSpan blockSpan(const View& view, const GridChart& g, int r0, int c0, int s,
                      const std::vector<ChartTriangle>& tris) {
    SurfaceSpan span;
    const std::uint32_t centreVertex = g.vertex(r0 + s / 2, c0 + s / 2);
    span.centre = dvec3(view.positionEye[centreVertex]);
    span.normal = dvec3(view.normalEye[centreVertex]);
    for (const ChartTriangle& t : tris)
        for (const auto& rc : t) {
            const std::uint32_t v = g.vertex(rc[0], rc[1]);
            span.radius =
                std::max(span.radius, glm::length(dvec3(view.positionEye[v]) - span.centre));
            span.spread =
                std::max(span.spread, angleBetween(dvec3(view.normalEye[v]), span.normal));
        }
    return span;
}

// The block's bound in steps, from its gaps and the view (the header's derivation).
double lightingBound(const MeshCharts& m, const View& view, std::size_t chart, int r0, int c0,
                     int s, const std::vector<ChartTriangle>& tris, const BlockGap& gap,
                     const PredictOptions& options, double& runOut, Kept& why, bool& culled) {
    why = Kept::Budget;
    if (!gap.valid) return kNoBound;
    const GridChart& g = m.charts.charts[chart];
    // Facing away in both drawings, cells and coarse triangles alike: culled, nothing drawn.
    if (!view.doubleSided && allAround(view.cellBack, g, chart, r0, c0, s) &&
        allFaceAway(view, g, tris)) {
        runOut = 0.0;
        culled = true;
        return 0.0;
    }
    const std::optional<RayReach> reach =
        rayReach(m, view, chart, r0, c0, s, tris, gap, options, why);
    if (!reach) return kNoBound;
    runOut = reach->run;
    if (!std::isfinite(reach->phi)) return kNoBound;
    return view.steps * lightsBound(view.frame, blockSpan(view, g, r0, c0, s, tris), *reach);
}

} // namespace

BlockBound blockBound(const MeshCharts& m, const View& view, std::size_t chart, int r0, int c0,
                      int s, const std::vector<ChartVertex>& outline,
                      const PredictOptions& options) {
    BlockBound b;
    const std::vector<ChartTriangle> tris = coarseBlockTriangles(outline, r0, c0, s);
    b.steps = lightingBound(m, view, chart, r0, c0, s, tris, blockGap(m, chart, r0, c0, s, tris),
                            options, b.run, b.why, b.culled);
    return b;
}

std::vector<ChartVertex> cornersOf(int r0, int c0, int s) {
    return {{r0, c0}, {r0 + s, c0}, {r0 + s, c0 + s}, {r0, c0 + s}};
}

View makeView(const MeshCharts& m, const Scene& scene, const Mesh& mesh, const Instance& instance,
              const Frame& frame, double scale, int threads) {
    EyeMesh eye = eyeMesh(mesh, instance, frame, threads);
    View view{frame,
              std::move(eye.positionEye),
              std::move(eye.normalEye),
              {},
              {},
              scene.materialOf(mesh).doubleSided,
              scale,
              eye.mirrored,
              0.0};
    const std::vector<char>& facing = eye.facing;
    for (std::size_t k = 0; k < m.charts.charts.size(); ++k) {
        const GridChart& g = m.charts.charts[k];
        std::vector<char> front(static_cast<std::size_t>(g.rows * g.columns), 0);
        std::vector<char> back(front.size(), 0);
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c) {
                const auto all = [&](char side) {
                    bool every = m.charts.whole(k, r, c);
                    for (std::int32_t t : m.charts.trianglesOf(k, r, c))
                        every = every && t >= 0 && facing[static_cast<std::size_t>(t)] == side;
                    return every;
                };
                front[static_cast<std::size_t>(r * g.columns + c)] = all(1);
                back[static_cast<std::size_t>(r * g.columns + c)] = all(0);
            }
        view.cellFront.push_back(std::move(front));
        view.cellBack.push_back(std::move(back));
    }
    view.steps = 255.0 * largestTexel(scene, mesh);
    return view;
}

} // namespace shadelab::choice
