#pragma once
// Ray against Newell's 32 bicubic Bezier patches (procedural::teapotPatch), in teapot()'s
// Y-up model space. Each patch is cut into kLeafCells x kLeafCells cells, and each cell in
// four again until the surface's normal turns by no more than a few degrees across it, so a
// ray can cross one cell twice only at grazing incidence. A cell's Bezier sub-patch lies
// inside the convex hull of its 16 control points (de Casteljau), so the box of those points
// bounds the true surface and a bounding volume hierarchy over the boxes finds every cell a
// ray can touch. In each such cell Newton's method solves P(u, v) = o + t d for (u, v, t) from
// the cell's centre; where it fails, converges outside the cell, or lands at grazing incidence
// (where a second root may sit close by), the cell is split in four, down to kMaxSplits times,
// each quarter tested against its own control-point box first. docs/exact.md has the
// measurements behind these choices.
#include <array>
#include <vector>

#include "exact/surfaces.h"

namespace shadelab::exact {

class TeapotIntersector {
public:
    static constexpr int kLeafCells = 8; // cells per patch side before refinement by curvature
    static constexpr int kMaxSplits = 3; // further halvings of a cell where Newton needs them

    TeapotIntersector();
    // Built once, shared by every thread (read only after construction).
    static const TeapotIntersector& shared();

    // Counters for docs/exact.md: cells given to Newton and how often one was split.
    struct Statistics {
        long long cellsTried = 0, splits = 0;
    };
    int cellCount() const { return static_cast<int>(cells_.size()); }

    // Every crossing in [tMin, tMax]; texcoord = the patch's (u, v), as teapot() sets it. With
    // nearestFrontOnly, the search stops short of what lies behind the nearest crossing from
    // outside (dot(normal, direction) < 0): all an opaque single-sided surface lets through.
    void intersect(const RayModel& ray, double tMin, double tMax, HitList& hits,
                   bool nearestFrontOnly = false, Statistics* statistics = nullptr) const;

private:
    struct Cell {
        int patch = 0;
        double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
        Box box;
    };
    struct Node {
        Box box;
        int first = 0;           // leaf: the first of its cells
        int count = 0;           // leaf: how many cells; 0 for an inner node
        int left = 0, right = 0; // inner: the children's indices in nodes_
    };
    struct Query;

    void addCell(Cell cell, int refinement);
    int build(int first, int count);
    void solveCell(Query& query, const Cell& cell, int depth) const;

    std::vector<std::array<dvec3, 16>> patches_;
    std::vector<Cell> cells_;
    std::vector<Node> nodes_;
};

} // namespace shadelab::exact
