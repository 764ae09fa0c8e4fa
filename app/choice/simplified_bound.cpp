#include "choice/simplified_bound.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>

#include "choice/block_bound.h"
#include "choice/chart_data.h"
#include "choice/patch_bound.h"
#include "core/in_halves.h"
#include "scene/coarse_grid.h"

namespace shadelab::choice {
namespace {

// The blocks drawn coarse, of every size at once (docs/auto.md "Fewer triangles"):
// 1. every aligned block of every size bounded with its corners alone;
// 2. from the largest size down, each block within budget, farther from another sheet of the
//    mesh than the rays' runs can cross (so no depth order changes), and not inside a larger
//    coarse block, is coarse;
// 3. each coarse block whose outline gains vertices of its finer neighbours is bounded again
//    as its fan; one that misses is made finer (its four quarters where they qualify, else its
//    cells), and its neighbours are checked again, until none misses.
struct BlockChoice {
    const MeshCharts& m;
    const View& view;
    double within;
    const PredictOptions& options;
    // Per size (kSimplifiedBlockSizes), per chart, per aligned block: its first bound.
    std::vector<std::vector<std::vector<BlockBound>>> first;
    double longestRun = 0.0; // of the blocks within budget with another sheet near

    static std::size_t sizeIndexOf(int size) {
        std::size_t i = 0;
        while (kSimplifiedBlockSizes[i] != size)
            ++i;
        return i;
    }
    std::size_t blockIndex(std::size_t chart, int r0, int c0, int size) const {
        const int columns = m.charts.charts[chart].columns / size;
        return static_cast<std::size_t>((r0 / size) * columns + c0 / size);
    }
    double sheetDistance(std::size_t chart, int r0, int c0, int size) const {
        return m.otherSheet.empty()
                   ? kNoBound
                   : m.otherSheet[sizeIndexOf(size)][chart][blockIndex(chart, r0, c0, size)];
    }
    // Whether a block bounded as `b` may be coarse (Kept::No): within budget, and where another
    // sheet is near, its ray's run no longer than the longest counted (longestRun) and that
    // sheet farther than both runs.
    Kept allows(const BlockBound& b, std::size_t chart, int r0, int c0, int size) const {
        if (b.culled) return Kept::No; // draws nothing in either drawing: no sheet to cross
        if (!(b.steps < within)) return std::isfinite(b.steps) ? Kept::Budget : b.why;
        const double sheet = sheetDistance(chart, r0, c0, size);
        if (options.ignoreContours || !std::isfinite(sheet)) return Kept::No;
        return b.run <= longestRun && sheet > (b.run + longestRun) / view.scale ? Kept::No
                                                                                : Kept::Sheet;
    }
    const BlockBound& firstBound(std::size_t chart, int r0, int c0, int size) const {
        return first[sizeIndexOf(size)][chart][blockIndex(chart, r0, c0, size)];
    }
};

// The first bounds (corners alone) of the listed blocks of `size` not bounded yet, on two
// threads; a block that does not fit (past the chart, or a cell left out) stays infinite.
struct BlockAt {
    std::size_t chart;
    int r0, c0;
};
void boundBlocks(BlockChoice& choice, int size, const std::vector<BlockAt>& blocks) {
    std::vector<std::vector<BlockBound>>& bounds = choice.first[BlockChoice::sizeIndexOf(size)];
    inHalves(blocks.size(), choice.options.threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const auto [k, r0, c0] = blocks[i];
            BlockBound& b = bounds[k][choice.blockIndex(k, r0, c0, size)];
            if (b.bounded) continue;
            if (blockFits(choice.m.charts, k, r0, c0, size))
                b = blockBound(choice.m, choice.view, k, r0, c0, size, cornersOf(r0, c0, size),
                               choice.options);
            b.bounded = true;
        }
    });
}

const BlockBound& ensureFirst(BlockChoice& choice, std::size_t chart, int r0, int c0, int size) {
    boundBlocks(choice, size, {{chart, r0, c0}});
    return choice.firstBound(chart, r0, c0, size);
}

// Step 1: room for every aligned block's first bound, computed where it is asked for; those near
// another sheet at once, for the longest run any of them may have (BlockChoice::longestRun).
void firstBounds(BlockChoice& choice) {
    const GridCharts& charts = choice.m.charts;
    for (const int size : kSimplifiedBlockSizes) {
        std::vector<std::vector<BlockBound>> perChart;
        std::vector<BlockAt> nearSheets;
        for (std::size_t k = 0; k < charts.charts.size(); ++k) {
            const Tiling t = tilingOf(charts, size)[k];
            perChart.emplace_back(static_cast<std::size_t>(t.rows * t.columns));
            for (int r0 = 0; r0 < t.rows * size; r0 += size)
                for (int c0 = 0; c0 < t.columns * size; c0 += size)
                    if (std::isfinite(choice.sheetDistance(k, r0, c0, size)))
                        nearSheets.push_back({k, r0, c0});
        }
        choice.first.push_back(std::move(perChart));
        boundBlocks(choice, size, nearSheets);
        for (const auto& [k, r0, c0] : nearSheets) {
            const BlockBound& b = choice.firstBound(k, r0, c0, size);
            if (b.steps < choice.within && std::isfinite(b.run))
                choice.longestRun = std::max(choice.longestRun, b.run);
        }
    }
}

// The drawing being chosen: its blocks, which block covers each cell, the vertices it uses.
struct Layout {
    CoarseBlocks coarse;
    std::vector<std::vector<std::int32_t>> owner; // per chart, per cell: its block's first cell
    std::vector<std::vector<double>> bound;       // per chart, per first cell: the block's bound

    void place(const GridChart& g, std::size_t chart, int r0, int c0, int size, double steps) {
        const std::size_t origin = static_cast<std::size_t>(r0 * g.columns + c0);
        coarse[chart][origin] = static_cast<std::uint8_t>(size);
        bound[chart][origin] = steps;
        for (int r = r0; r < r0 + size; ++r)
            for (int c = c0; c < c0 + size; ++c)
                owner[chart][static_cast<std::size_t>(r * g.columns + c)] =
                    static_cast<std::int32_t>(origin);
    }
    void clear(const GridChart& g, std::size_t chart, int r0, int c0, int size) {
        coarse[chart][static_cast<std::size_t>(r0 * g.columns + c0)] = 0;
        for (int r = r0; r < r0 + size; ++r)
            for (int c = c0; c < c0 + size; ++c)
                owner[chart][static_cast<std::size_t>(r * g.columns + c)] = -1;
    }
};

// Step 2: the largest blocks first, each where its first bound allows and no coarse block
// covers it yet.
Layout placeBlocks(BlockChoice& choice) {
    const GridCharts& charts = choice.m.charts;
    Layout layout{noCoarseBlocks(charts), {}, {}};
    for (const GridChart& g : charts.charts) {
        layout.owner.emplace_back(static_cast<std::size_t>(g.rows * g.columns), -1);
        layout.bound.emplace_back(static_cast<std::size_t>(g.rows * g.columns), 0.0);
    }
    for (std::size_t i = std::size(kSimplifiedBlockSizes); i-- > 0;) {
        const int size = kSimplifiedBlockSizes[i];
        std::vector<BlockAt> open; // not inside a larger coarse block
        for (std::size_t k = 0; k < charts.charts.size(); ++k) {
            const GridChart& g = charts.charts[k];
            for (int r0 = 0; r0 + size <= g.rows; r0 += size)
                for (int c0 = 0; c0 + size <= g.columns; c0 += size)
                    if (layout.owner[k][static_cast<std::size_t>(r0 * g.columns + c0)] < 0)
                        open.push_back({k, r0, c0});
        }
        boundBlocks(choice, size, open);
        for (const auto& [k, r0, c0] : open) {
            const BlockBound& b = choice.firstBound(k, r0, c0, size);
            if (choice.allows(b, k, r0, c0, size) == Kept::No)
                layout.place(charts.charts[k], k, r0, c0, size, b.steps);
        }
    }
    return layout;
}

struct Pending {
    std::size_t chart;
    int r0, c0, size;
};

// The coarse blocks that touch the block at (r0, c0) of `size` across an edge or a corner.
void pushNeighbours(const Layout& layout, const GridChart& g, std::size_t chart, int r0, int c0,
                    int size, std::deque<Pending>& pending) {
    const auto at = [&](int r, int c) {
        const std::optional<std::size_t> cell = g.cell(r, c);
        if (!cell) return;
        const std::int32_t origin = layout.owner[chart][*cell];
        if (origin < 0) return;
        const int size0 = layout.coarse[chart][static_cast<std::size_t>(origin)];
        if (size0 > 0) pending.push_back({chart, origin / g.columns, origin % g.columns, size0});
    };
    for (int k = -1; k <= size; ++k) {
        at(r0 - 1, c0 + k);
        at(r0 + size, c0 + k);
        at(r0 + k, c0 - 1);
        at(r0 + k, c0 + size);
    }
}

// Step 3: a block whose outline has gained vertices is bounded as its fan; one that misses is
// made finer, its neighbours checked again.
void stitchBlocks(BlockChoice& choice, Layout& layout) {
    const GridCharts& charts = choice.m.charts;
    UsedVertices used(charts, layout.coarse);
    std::deque<Pending> pending;
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c)
                if (const int size = layout.coarse[k][static_cast<std::size_t>(r * g.columns + c)])
                    pending.push_back({k, r, c, size});
    }
    while (!pending.empty()) {
        const auto [k, r0, c0, size] = pending.front();
        pending.pop_front();
        const GridChart& g = charts.charts[k];
        if (layout.coarse[k][static_cast<std::size_t>(r0 * g.columns + c0)] != size) continue;
        const std::vector<ChartVertex> outline = blockOutline(used, k, r0, c0, size);
        if (outline.size() == 4) continue; // its corners alone: its first bound holds
        const BlockBound b =
            blockBound(choice.m, choice.view, k, r0, c0, size, outline, choice.options);
        if (choice.allows(b, k, r0, c0, size) == Kept::No) {
            layout.bound[k][static_cast<std::size_t>(r0 * g.columns + c0)] = b.steps;
            continue;
        }
        // Finer: each quarter where its first bound allows it, else its cells.
        layout.clear(g, k, r0, c0, size);
        const int half = size / 2;
        for (int dr = 0; dr < size; dr += half)
            for (int dc = 0; dc < size; dc += half) {
                const int r = r0 + dr, c = c0 + dc;
                const bool quarter =
                    half >= kSimplifiedBlockSizes[0] &&
                    choice.allows(ensureFirst(choice, k, r, c, half), k, r, c, half) == Kept::No;
                if (quarter) {
                    layout.place(g, k, r, c, half, choice.firstBound(k, r, c, half).steps);
                    used.useCorners(k, r, c, half);
                    pending.push_back({k, r, c, half});
                } else {
                    for (int rr = r; rr < r + half; ++rr)
                        for (int cc = c; cc < c + half; ++cc)
                            used.useCorners(k, rr, cc, 1);
                }
            }
        pushNeighbours(layout, g, k, r0, c0, size, pending);
    }
}

// What the chosen blocks are: how many of each size, the cells they cover, and why each other
// cell keeps its own triangles (the reason its 2 x 2 block was refused; past the last whole block,
// or a cell left out: over budget).
SimplifiedBlocks describeBlocks(BlockChoice& choice, const Layout& layout, double& bound) {
    const GridCharts& charts = choice.m.charts;
    SimplifiedBlocks out;
    bound = 0.0;
    const int smallest = kSimplifiedBlockSizes[0];
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.columns; ++c) {
                const std::size_t cell = static_cast<std::size_t>(r * g.columns + c);
                ++out.cells;
                if (const int size = layout.coarse[k][cell]) {
                    ++out.coarse[choice.sizeIndexOf(size)];
                    out.largest = std::max(out.largest, size);
                    bound = std::max(bound, layout.bound[k][cell]);
                }
                if (layout.owner[k][cell] >= 0) {
                    ++out.cellsCoarse;
                    continue;
                }
                const int r0 = r / smallest * smallest, c0 = c / smallest * smallest;
                Kept why = Kept::Budget;
                if (blockFits(charts, k, r0, c0, smallest))
                    why = choice.allows(ensureFirst(choice, k, r0, c0, smallest), k, r0, c0,
                                        smallest);
                if (why == Kept::Contour)
                    ++out.atContours;
                else if (why == Kept::Sheet)
                    ++out.nearSheets;
                else
                    ++out.overBudget; // refused, or refused only once stitched
            }
    }
    return out;
}

} // namespace

namespace {
// The instance's scale where the candidate may be tried (maySimplify), else none.
std::optional<double> simplifiableScale(const Scene& scene, std::size_t instanceIndex,
                                        const Frame& frame) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    const Material& material = scene.materialOf(mesh);
    if (frame.normals != NormalSource::File || mesh.normals.size() != mesh.positions.size() ||
        mesh.normalsAsInterpolated || material.baseColorTexture >= 0 || !mesh.colors.empty())
        return std::nullopt;
    return similarityScale(instanceMatrices(frame, instance).eyeFromModel);
}
} // namespace

bool maySimplify(const Scene& scene, std::size_t instance, const Frame& frame) {
    return simplifiableScale(scene, instance, frame).has_value();
}

std::optional<Candidate> simplifiedCandidate(const Scene& scene, std::size_t instanceIndex,
                                             const Frame& frame, double within,
                                             const PrimitiveCost& cost,
                                             const PredictOptions& options) {
    const std::optional<double> scale = simplifiableScale(scene, instanceIndex, frame);
    if (!scale) return std::nullopt;
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    if (!mesh.grid)
        return patchCandidate(scene, instanceIndex, frame, *scale, within, cost, options);
    const std::shared_ptr<const ChartData> data = chartData(mesh);
    if (!data) return std::nullopt;
    const MeshCharts charts = meshChartsOf(*data, mesh);
    const View view = makeView(charts, scene, mesh, instance, frame, *scale, options.threads);
    BlockChoice choice{charts, view, within, options, {}, 0.0};
    firstBounds(choice);
    Layout layout = placeBlocks(choice);
    stitchBlocks(choice, layout);
    double bound = 0.0;
    const SimplifiedBlocks blocks = describeBlocks(choice, layout, bound);
    if (blocks.cellsCoarse == 0) return std::nullopt;
    Candidate c = fewerTriangles(coarseMesh(mesh, charts.charts, layout.coarse), instance, cost);
    c.blocks = blocks;
    c.bound = bound;
    return c;
}

} // namespace shadelab::choice
