#include "exact/teapot_intersector.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/procedural.h"

namespace shadelab::exact {
namespace {

using Patch = std::array<dvec3, 16>;
using Curve = std::array<dvec3, 4>;

// Closer than this along the ray, two roots are one point found twice: from two cells that
// share an edge, or from two patches that share a seam. The teapot is about 6 units across.
constexpr double kSameHitDistance = 1e-9;
// Cells are refined until every normal in one lies within kCellNormalCone of the normal at its
// centre, so any two normals of a cell differ by at most twice that (12 degrees, sampled on a
// 5 x 5 grid). A ray that crosses a cell twice is parallel to the surface somewhere between,
// so at both crossings |cos(normal, ray)| <= sin(12 degrees) = 0.21: below kGrazingCosine,
// where solveCell looks for the twin.
constexpr double kCellNormalCone = 6.0 * std::numbers::pi / 180.0;
constexpr int kMaxCellRefinements = 5;
constexpr double kGrazingCosine = 0.25;

// The control points of a cubic Bezier curve restricted to [a, b]: split at b, then split the
// left part at a / b (de Casteljau both times).
Curve curveSegment(const Curve& p, double a, double b) {
    const auto split = [](const Curve& q, double s, bool keepLeft) {
        const dvec3 q01 = glm::mix(q[0], q[1], s), q12 = glm::mix(q[1], q[2], s),
                    q23 = glm::mix(q[2], q[3], s);
        const dvec3 q012 = glm::mix(q01, q12, s), q123 = glm::mix(q12, q23, s);
        const dvec3 q0123 = glm::mix(q012, q123, s);
        return keepLeft ? Curve{q[0], q01, q012, q0123} : Curve{q0123, q123, q23, q[3]};
    };
    const Curve left = b < 1.0 ? split(p, b, true) : p;
    if (a <= 0.0) return left;
    return split(left, a / b, false);
}

// The Bezier control points of the patch over [u0, u1] x [v0, v1].
Patch subPatch(const Patch& control, double u0, double u1, double v0, double v1) {
    Patch rowsCut;
    for (std::size_t i = 0; i < 4; ++i) { // each row runs along v
        const Curve row = curveSegment(
            {control[4 * i], control[4 * i + 1], control[4 * i + 2], control[4 * i + 3]}, v0, v1);
        for (std::size_t j = 0; j < 4; ++j)
            rowsCut[4 * i + j] = row[j];
    }
    Patch result;
    for (std::size_t j = 0; j < 4; ++j) { // each column runs along u
        const Curve column =
            curveSegment({rowsCut[j], rowsCut[4 + j], rowsCut[8 + j], rowsCut[12 + j]}, u0, u1);
        for (std::size_t i = 0; i < 4; ++i)
            result[4 * i + j] = column[i];
    }
    return result;
}

// The box of the control points, a little larger so rounding in the subdivision cannot put
// a surface point outside it.
Box controlBox(const Patch& control) {
    Box box;
    for (const dvec3& p : control)
        box.add(p);
    const double pad = 1e-9 * (1.0 + std::max(glm::length(box.min), glm::length(box.max)));
    box.min -= dvec3(pad);
    box.max += dvec3(pad);
    return box;
}

struct NewtonResult {
    bool converged = false;
    double u = 0.0, v = 0.0, t = 0.0;
};

// Solves P(u, v) - (o + t d) = 0 from (u, v) with t the projection of P(u, v) on the ray.
NewtonResult newton(const Patch& control, const RayModel& ray, double u, double v) {
    procedural::BezierPatchPoint point = procedural::evaluateBezierPatch(control, u, v);
    double t = glm::dot(point.position - ray.origin, ray.direction);
    const dvec3 minusD = -ray.direction;
    for (int iteration = 0; iteration < 24; ++iteration) {
        const dvec3 residual = point.position - (ray.origin + t * ray.direction);
        // [dP/du dP/dv -d] (du, dv, dt) = -residual, by Cramer's rule.
        const dvec3 bxc = glm::cross(point.dPdv, minusD);
        const double det = glm::dot(point.dPdu, bxc);
        if (!(std::abs(det) > 0.0)) return {};
        const double du = -glm::dot(residual, bxc) / det;
        const double dv = -glm::dot(point.dPdu, glm::cross(residual, minusD)) / det;
        const double dt = -glm::dot(point.dPdu, glm::cross(point.dPdv, residual)) / det;
        u += du;
        v += dv;
        t += dt;
        if (!(u > -0.5 && u < 1.5 && v > -0.5 && v < 1.5)) return {}; // left the patch
        point = procedural::evaluateBezierPatch(control, u, v);
        if (std::abs(du) + std::abs(dv) < 1e-13 && std::abs(dt) < 1e-12 * (1.0 + std::abs(t))) {
            const dvec3 last = point.position - (ray.origin + t * ray.direction);
            if (glm::dot(last, last) < 1e-20) return {true, u, v, t};
            return {};
        }
    }
    return {};
}

} // namespace

struct TeapotIntersector::Query {
    RayModel ray;
    dvec3 inverseDirection;
    double tMin, tMax; // tMax shrinks to the nearest front crossing with nearestFrontOnly
    bool nearestFrontOnly;
    HitList* hits;
    Statistics* statistics;
};

TeapotIntersector::TeapotIntersector() {
    const int patchCount = procedural::teapotPatchCount();
    for (int p = 0; p < patchCount; ++p)
        patches_.push_back(procedural::teapotPatch(p));
    constexpr double step = 1.0 / kLeafCells;
    for (int p = 0; p < patchCount; ++p)
        for (int i = 0; i < kLeafCells; ++i)
            for (int j = 0; j < kLeafCells; ++j)
                addCell({p, i * step, (i + 1) * step, j * step, (j + 1) * step, {}}, 0);
    nodes_.reserve(2 * cells_.size());
    build(0, static_cast<int>(cells_.size()));
}

void TeapotIntersector::addCell(Cell cell, int refinement) {
    const Patch& control = patches_[static_cast<std::size_t>(cell.patch)];
    const dvec3 centreNormal = procedural::bezierPatchNormal(control, 0.5 * (cell.u0 + cell.u1),
                                                             0.5 * (cell.v0 + cell.v1));
    double widest = 0.0;
    for (int i = 0; i <= 4; ++i)
        for (int j = 0; j <= 4; ++j) {
            const dvec3 normal =
                procedural::bezierPatchNormal(control, cell.u0 + (cell.u1 - cell.u0) * i / 4.0,
                                              cell.v0 + (cell.v1 - cell.v0) * j / 4.0);
            widest =
                std::max(widest, std::acos(std::clamp(glm::dot(normal, centreNormal), -1.0, 1.0)));
        }
    if (widest > kCellNormalCone && refinement < kMaxCellRefinements) {
        const double uMid = 0.5 * (cell.u0 + cell.u1), vMid = 0.5 * (cell.v0 + cell.v1);
        addCell({cell.patch, cell.u0, uMid, cell.v0, vMid, {}}, refinement + 1);
        addCell({cell.patch, uMid, cell.u1, cell.v0, vMid, {}}, refinement + 1);
        addCell({cell.patch, cell.u0, uMid, vMid, cell.v1, {}}, refinement + 1);
        addCell({cell.patch, uMid, cell.u1, vMid, cell.v1, {}}, refinement + 1);
        return;
    }
    cell.box = controlBox(subPatch(control, cell.u0, cell.u1, cell.v0, cell.v1));
    cells_.push_back(cell);
}

const TeapotIntersector& TeapotIntersector::shared() {
    static const TeapotIntersector intersector;
    return intersector;
}

// Median split along the longest axis of the cells' centres; leaves of at most two cells.
int TeapotIntersector::build(int first, int count) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Box box, centres;
    for (int k = first; k < first + count; ++k) {
        const Box& cellBox = cells_[static_cast<std::size_t>(k)].box;
        box.add(cellBox);
        centres.add(0.5 * (cellBox.min + cellBox.max));
    }
    nodes_[static_cast<std::size_t>(index)].box = box;
    if (count <= 2) {
        nodes_[static_cast<std::size_t>(index)].first = first;
        nodes_[static_cast<std::size_t>(index)].count = count;
        return index;
    }
    const dvec3 extent = centres.max - centres.min;
    const int axis =
        extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const auto begin = cells_.begin() + first;
    std::nth_element(begin, begin + count / 2, begin + count, [axis](const Cell& a, const Cell& b) {
        return a.box.min[axis] + a.box.max[axis] < b.box.min[axis] + b.box.max[axis];
    });
    const int left = build(first, count / 2);
    const int right = build(first + count / 2, count - count / 2);
    nodes_[static_cast<std::size_t>(index)].left = left;
    nodes_[static_cast<std::size_t>(index)].right = right;
    return index;
}

void TeapotIntersector::intersect(const RayModel& ray, double tMin, double tMax, HitList& hits,
                                  bool nearestFrontOnly, Statistics* statistics) const {
    Query query{ray, 1.0 / ray.direction, tMin, tMax, nearestFrontOnly, &hits, statistics};
    // Depth first, the nearer child first, so that a front crossing found early prunes the rest.
    int stack[64];
    int top = 0;
    if (rayHitsBox(nodes_[0].box, ray.origin, query.inverseDirection, tMin, tMax)) stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
        if (node.count > 0) {
            for (int k = node.first; k < node.first + node.count; ++k) {
                const Cell& cell = cells_[static_cast<std::size_t>(k)];
                if (rayHitsBox(cell.box, ray.origin, query.inverseDirection, query.tMin,
                               query.tMax))
                    solveCell(query, cell, 0);
            }
            continue;
        }
        double entryLeft = 0.0, entryRight = 0.0;
        const bool left = rayHitsBox(nodes_[static_cast<std::size_t>(node.left)].box, ray.origin,
                                     query.inverseDirection, query.tMin, query.tMax, &entryLeft);
        const bool right = rayHitsBox(nodes_[static_cast<std::size_t>(node.right)].box, ray.origin,
                                      query.inverseDirection, query.tMin, query.tMax, &entryRight);
        if (left && right) {
            const bool leftFirst = entryLeft <= entryRight;
            stack[top++] = leftFirst ? node.right : node.left;
            stack[top++] = leftFirst ? node.left : node.right;
        } else if (left) {
            stack[top++] = node.left;
        } else if (right) {
            stack[top++] = node.right;
        }
    }
}

void TeapotIntersector::solveCell(Query& query, const Cell& cell, int depth) const {
    if (query.statistics) ++query.statistics->cellsTried;
    const Patch& control = patches_[static_cast<std::size_t>(cell.patch)];
    const NewtonResult root =
        newton(control, query.ray, 0.5 * (cell.u0 + cell.u1), 0.5 * (cell.v0 + cell.v1));
    // A root on the cell's edge belongs to both neighbours; the duplicate is dropped below.
    constexpr double edge = 1e-9;
    const bool inCell = root.converged && root.u >= cell.u0 - edge && root.u <= cell.u1 + edge &&
                        root.v >= cell.v0 - edge && root.v <= cell.v1 + edge;
    bool grazing = false;
    if (root.converged) {
        const double u = std::clamp(root.u, 0.0, 1.0), v = std::clamp(root.v, 0.0, 1.0);
        const dvec3 normal = procedural::bezierPatchNormal(control, u, v);
        grazing = std::abs(glm::dot(normal, query.ray.direction)) < kGrazingCosine;
        if (inCell && root.t >= query.tMin && root.t <= query.tMax) {
            bool known = false;
            for (int i = 0; i < query.hits->size() && !known; ++i)
                known = std::abs((*query.hits)[i].t - root.t) < kSameHitDistance;
            if (!known) query.hits->insert({root.t, normal, dvec2(u, v)});
            if (query.nearestFrontOnly && glm::dot(normal, query.ray.direction) < 0.0)
                query.tMax = std::min(query.tMax, root.t + kSameHitDistance);
        }
    }
    // Only a clear root inside the cell settles it. Split where Newton found nothing (the ray
    // may still cross the cell near its silhouette), a grazing root (its twin may be in the
    // cell too), or a root outside the cell: where a patch folds over (the rim's lip) the
    // ray's other crossing can attract Newton from a cell that holds one of its own.
    if (depth >= kMaxSplits || (inCell && !grazing)) return;
    if (query.statistics) ++query.statistics->splits;
    const double uMid = 0.5 * (cell.u0 + cell.u1), vMid = 0.5 * (cell.v0 + cell.v1);
    for (int quarter = 0; quarter < 4; ++quarter) {
        Cell part{cell.patch,
                  quarter & 1 ? uMid : cell.u0,
                  quarter & 1 ? cell.u1 : uMid,
                  quarter & 2 ? vMid : cell.v0,
                  quarter & 2 ? cell.v1 : vMid,
                  {}};
        part.box = controlBox(subPatch(control, part.u0, part.u1, part.v0, part.v1));
        if (rayHitsBox(part.box, query.ray.origin, query.inverseDirection, query.tMin, query.tMax))
            solveCell(query, part, depth + 1);
    }
}

} // namespace shadelab::exact
