#include "choice/patch_bound.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "choice/block_bound.h"
#include "choice/eye_mesh.h"
#include "choice/light_terms.h"
#include "choice/patch_data.h"
#include "core/in_halves.h"

namespace shadelab::choice {
namespace {

// The mesh seen from the eye, with what the bound asks of the instance and its material.
struct PatchView {
    const PatchData& data;
    const EyeMesh& eye;
    const Frame& frame;
    double scale = 1.0;
    bool doubleSided = false;
    double steps = 0.0; // 255 x the largest texel
    const PredictOptions& options;

    dvec3 at(std::uint32_t v) const { return dvec3(eye.positionEye[v]); }
    // A triangle's normal towards its front, eye space (not unit).
    dvec3 face(const std::uint32_t* v) const {
        const dvec3 f = glm::cross(at(v[1]) - at(v[0]), at(v[2]) - at(v[0]));
        return eye.mirrored ? -f : f;
    }
};

// Whether every triangle of the patch and of its ring faces `side` (1 front, 0 back).
bool allFacing(const PatchView& v, std::size_t p, char side) {
    const std::vector<std::uint32_t>* lists[] = {&v.data.patches[p].triangles,
                                                 &v.data.geometry[p].ring};
    for (const std::vector<std::uint32_t>* list : lists)
        for (const std::uint32_t t : *list)
            if (v.eye.facing[t] != side) return false;
    return true;
}

// Whether every triangle of `indices` faces away from the eye (its plane's side).
bool allFaceAway(const PatchView& v, const std::vector<std::uint32_t>& indices) {
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        if (!(glm::dot(v.face(&indices[i]), -v.at(indices[i])) < 0.0)) return false;
    return true;
}

// The least cosine of the angle between a ray to a corner and its triangle's normal (0 where one
// faces away): over a plane, the cosine is least at the farthest point, a corner.
double leastCosine(const PatchView& v, const std::vector<std::uint32_t>& indices) {
    double least = 1.0;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        const dvec3 f = v.face(&indices[i]);
        const double length = glm::length(f);
        if (length == 0.0) continue; // on a line: drawn as nothing
        if (!(length > 0.0)) return 0.0;
        for (int k = 0; k < 3; ++k)
            least = std::min(least, glm::dot(f / length, -glm::normalize(v.at(indices[i + k]))));
    }
    return std::max(least, 0.0);
}

// The patch around its centre vertex, eye space: every vertex of it, so x_c and x_f alike.
SurfaceSpan patchSpan(const PatchView& v, const PatchGeometry& g) {
    SurfaceSpan span;
    span.centre = v.at(g.centre);
    span.normal = dvec3(v.eye.normalEye[g.centre]);
    for (const std::uint32_t x : g.vertices) {
        span.radius = std::max(span.radius, glm::length(v.at(x) - span.centre));
        span.spread = std::max(span.spread, angleBetween(dvec3(v.eye.normalEye[x]), span.normal));
    }
    return span;
}

struct PatchBound {
    double steps = kNoBound, run = kNoBound;
    Kept why = Kept::Budget; // where steps is infinite
    bool culled = false;     // facing away in both drawings: nothing drawn, no depth written
};

// How the patch and its ring face the eye, the same for every level.
struct PatchFacing {
    bool front = false, back = false; // all of them
};

// A level's bound in steps (the header's derivation).
PatchBound levelBound(const PatchView& v, std::size_t p, std::size_t level, const SurfaceSpan& span,
                      const PatchFacing& facing) {
    const PatchGeometry& g = v.data.geometry[p];
    const PatchLevelGap& gap = g.levels[level];
    const std::vector<std::uint32_t>& tris = v.data.patches[p].levels[level];
    PatchBound b;
    if (!gap.valid) return b;
    if (!v.doubleSided && facing.back && allFaceAway(v, tris)) {
        b.steps = b.run = 0.0;
        b.culled = true;
        return b;
    }
    // The negative control takes every ray head-on, blind to a contour in or next to the patch.
    b.why = Kept::Contour;
    if (!v.options.ignoreContours && !facing.front) return b;
    const double cosine = v.options.ignoreContours ? 1.0 : leastCosine(v, tris);
    if (!(cosine > 0.0)) return b;
    b.why = Kept::Budget;
    RayReach reach;
    reach.run = gap.gap * v.scale / cosine;
    const double sine = std::sqrt(std::max(0.0, 1.0 - cosine * cosine));
    const double along = reach.run * std::min(1.0, sine + gap.tilt) / std::cos(g.tilt);
    if (!(along <= g.ringWidth * v.scale)) return b; // x_f may lie past the ring
    reach.phi = gap.phi0 + g.turn / v.scale * along;
    if (!std::isfinite(reach.phi)) return b;
    b.run = reach.run;
    b.steps = v.steps * lightsBound(v.frame, span, reach);
    return b;
}

// What a patch is drawn as: 0 as it is, else its level + 1; and why not coarser.
struct PatchPick {
    std::uint8_t level = 0;
    PatchBound bound;
    Kept why = Kept::Budget;
    bool tried = false; // the patch has a level to try
};

// The coarsest level of the patch within budget; the reason the finest was refused, else.
PatchPick pickLevel(const PatchView& v, std::size_t p, double within) {
    PatchPick pick;
    const PatchGeometry& g = v.data.geometry[p];
    for (const std::vector<std::uint32_t>& level : v.data.patches[p].levels)
        pick.tried = pick.tried || !level.empty();
    if (pick.tried && g.crowded) pick.why = Kept::Sheet;       // a crowd of patches: another sheet
    if (!pick.tried || g.crowded || !g.overPlane) return pick; // else no bound: over budget
    const SurfaceSpan span = patchSpan(v, g);
    PatchFacing facing;
    facing.front = allFacing(v, p, 1);
    facing.back = !facing.front && allFacing(v, p, 0);
    for (std::size_t level = kPatchLevelCount; level-- > 0;) {
        if (!g.levels[level].valid) continue;
        const PatchBound b = levelBound(v, p, level, span, facing);
        if (b.culled || b.steps < within) {
            pick.level = static_cast<std::uint8_t>(level + 1);
            pick.bound = b;
            pick.why = Kept::No;
            return pick;
        }
        pick.why = std::isfinite(b.steps) ? Kept::Budget : b.why;
    }
    return pick;
}

// A simplified patch near another sheet keeps its triangles unless that sheet lies farther than
// its run and the longest run of any such patch (so no depth order changes), as the grid's.
void keepNearSheets(const PatchView& v, std::vector<PatchPick>& picks) {
    if (v.options.ignoreContours) return;
    double longestRun = 0.0;
    for (std::size_t p = 0; p < picks.size(); ++p)
        if (picks[p].level > 0 && std::isfinite(v.data.geometry[p].otherSheet))
            longestRun = std::max(longestRun, picks[p].bound.run);
    for (std::size_t p = 0; p < picks.size(); ++p) {
        const double sheet = v.data.geometry[p].otherSheet;
        if (picks[p].level == 0 || picks[p].bound.culled || !std::isfinite(sheet)) continue;
        if (sheet > (picks[p].bound.run + longestRun) / v.scale) continue;
        picks[p].level = 0;
        picks[p].why = Kept::Sheet;
    }
}

// What is drawn, counted by patch: how many at each level, why the others keep their triangles.
SimplifiedBlocks describePatches(const std::vector<PatchPick>& picks, double& bound) {
    SimplifiedBlocks out;
    out.patches = true;
    bound = 0.0;
    for (const PatchPick& pick : picks) {
        if (!pick.tried) continue;
        ++out.cells;
        if (pick.level > 0) {
            ++out.cellsCoarse;
            ++out.coarse[pick.level - 1];
            out.largest = std::max(out.largest, int{pick.level});
            bound = std::max(bound, pick.bound.steps);
        } else if (pick.why == Kept::Contour) {
            ++out.atContours;
        } else if (pick.why == Kept::Sheet) {
            ++out.nearSheets;
        } else {
            ++out.overBudget;
        }
    }
    return out;
}

} // namespace

std::optional<Candidate> patchCandidate(const Scene& scene, std::size_t instanceIndex,
                                        const Frame& frame, double scale, double within,
                                        const PrimitiveCost& cost, const PredictOptions& options) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    const std::shared_ptr<const PatchData> data = patchData(mesh);
    const EyeMesh eye = eyeMesh(mesh, instance, frame, options.threads);
    const bool doubleSided = scene.materialOf(mesh).doubleSided;
    const PatchView v{*data,  eye, frame, scale, doubleSided, 255.0 * largestTexel(scene, mesh),
                      options};
    std::vector<PatchPick> picks(data->patches.size());
    inHalves(
        picks.size(), options.threads,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t p = begin; p < end; ++p)
                picks[p] = pickLevel(v, p, within);
        },
        64);
    keepNearSheets(v, picks);
    double bound = 0.0;
    const SimplifiedBlocks blocks = describePatches(picks, bound);
    if (blocks.cellsCoarse == 0) return std::nullopt;
    std::vector<std::uint8_t> levelOf;
    for (const PatchPick& pick : picks)
        levelOf.push_back(pick.level);
    Candidate c = fewerTriangles(patchedMesh(mesh, data->patches, levelOf), instance, cost);
    c.blocks = blocks;
    c.bound = bound;
    return c;
}

} // namespace shadelab::choice
