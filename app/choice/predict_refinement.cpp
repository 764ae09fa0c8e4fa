#include "choice/predict_refinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "scene/subdivision.h"
#include "shading/drawing_choice.h"

namespace shadelab::choice {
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

// From the mesh as it is, each triangle over budget is cut by the factor its bound asks
// for: Gouraud's error shrinks with the square of the pieces' size where the lighting is
// smooth (linearly across a kink, which the next round catches), so a bound b wants the
// level times sqrt(b / target), with a margin; at least 1.25 times (a level more), at
// most 4 times a round, 2 times where the bound is infinite. The oracle doubles; the
// finer steps keep a neighbour, whose shared edges follow the finer side, from being cut
// further than it needs.
class GouraudRefinement {
public:
    GouraudRefinement(const RefinementInput& in, const PrimitiveCost& cost, double bestMs)
        : in_(in), cost_(cost), bestMs_(bestMs), triangles_(in.mesh.triangleCount()),
          own_(triangles_), span_(triangles_, 0.0), target_(0.85 * in.within),
          levels_(triangles_, 1), inPhong_(triangles_, 0) {
        // Each triangle's work as it is and its window span, for the cuts.
        for (std::size_t t = 0; t < triangles_; ++t) {
            own_[t].triangles = 1.0;
            if (in.window.drawn[t]) {
                own_[t] += in.window.work(t, in.frame.width, in.frame.height);
                span_[t] = windowSpan(in.window.corners(t));
            }
        }
    }

    std::optional<Candidate> run();

private:
    // What a cut's pieces amount to, as drawn: per parent, and the two parts of the drawing.
    struct CutParts {
        std::vector<DrawWork> parentPieces;
        DrawWork gouraud, phong;
        std::vector<std::uint32_t> gouraudIndices, phongIndices; // the two parts' index lists
    };
    // The largest piece bound of the Gouraud parents, and each one's worst piece.
    struct PieceBounds {
        double bound = 0.0;
        std::vector<double> worst;
    };

    int finerLevel(int level, double b) const;
    double phongOn(std::size_t t) const;
    int breakEven(std::size_t t) const;
    void refineOrPhong(std::size_t t, double b);
    double estimate() const;
    bool worthCutting() const;
    PieceBounds worstPieces(const Subdivided& cut, const std::vector<TriangleBound>& pieces) const;
    CutParts cutParts(const Subdivided& cut) const;
    bool moveDearParentsToPhong(const std::vector<DrawWork>& parentPieces);
    Candidate candidateOf(const Subdivided& cut, double bound, CutParts parts) const;

    const RefinementInput& in_;
    const PrimitiveCost& cost_;
    double bestMs_;
    std::size_t triangles_;
    std::vector<DrawWork> own_; // each triangle's work as it is
    std::vector<double> span_;  // and its window span
    double target_;             // what a cut aims a piece's bound at, with a margin
    std::vector<int> levels_;
    std::vector<char> inPhong_;
};

int GouraudRefinement::finerLevel(int level, double b) const {
    const double factor = std::isfinite(b) ? std::clamp(std::sqrt(b / target_), 1.25, 4.0) : 2.0;
    return std::min(kMaxSubdivisionLevel,
                    std::max(level + 1, static_cast<int>(std::ceil(level * factor))));
}

// A triangle is drawn in Phong instead (a mixed drawing) where Gouraud on its pieces
// would cost more than Phong on it whole: its next level passes the last at which the
// cost model's even cut is cheaper, or it stays over budget at the finest level (around
// a zero normal), or, once cut, its pieces as drawn cost more (the fans of a contour
// kept whole are slivers: their blocks, not their area, are what they cost).
double GouraudRefinement::phongOn(std::size_t t) const {
    DrawWork w = own_[t];
    w.vertices = kRunsPerPiece;
    return cost_.ms(ShadingMode::Phong, w);
}

int GouraudRefinement::breakEven(std::size_t t) const {
    const double limit = phongOn(t);
    int level = 0;
    for (int l = 1; l <= kMaxSubdivisionLevel; ++l) {
        if (!(cost_.ms(ShadingMode::Gouraud, evenCut(own_[t], span_[t], l)) < limit)) break;
        level = l;
    }
    return level;
}

void GouraudRefinement::refineOrPhong(std::size_t t, double b) {
    const int next = finerLevel(levels_[t], b);
    if (next > breakEven(t) || (levels_[t] == kMaxSubdivisionLevel)) {
        inPhong_[t] = 1;
        levels_[t] = 1; // its edges still follow its neighbours' cuts
    } else {
        levels_[t] = next;
    }
}

// What the drawing costs with these levels, cut evenly: its Gouraud and Phong draws.
double GouraudRefinement::estimate() const {
    DrawWork gouraud, phongPart;
    for (std::size_t t = 0; t < triangles_; ++t) {
        if (inPhong_[t]) {
            phongPart += own_[t];
            phongPart.vertices += kRunsPerPiece;
        } else {
            gouraud += evenCut(own_[t], span_[t], levels_[t]);
        }
    }
    gouraud.draws = 1.0;
    phongPart.draws = phongPart.triangles > 0.0 ? 1.0 : 0.0;
    return cost_.ms(ShadingMode::Gouraud, gouraud) + cost_.ms(ShadingMode::Phong, phongPart);
}

// Another round is worth it while a triangle is left to Gouraud, the estimate beats bestMs and
// the cut stays within half the subdivision's limit.
bool GouraudRefinement::worthCutting() const {
    std::size_t gouraudLeft = 0, estimateTriangles = 0;
    for (std::size_t t = 0; t < triangles_; ++t) {
        gouraudLeft += !inPhong_[t];
        estimateTriangles +=
            static_cast<std::size_t>(levels_[t]) * static_cast<std::size_t>(levels_[t]);
    }
    return !(gouraudLeft == 0 || !(estimate() < bestMs_) ||
             estimateTriangles > kMaxSubdividedTriangles / 2);
}

GouraudRefinement::PieceBounds
GouraudRefinement::worstPieces(const Subdivided& cut,
                               const std::vector<TriangleBound>& pieces) const {
    PieceBounds b;
    b.worst.assign(triangles_, 0.0); // each Gouraud parent's worst piece
    for (std::size_t piece = 0; piece < pieces.size(); ++piece) {
        const std::uint32_t parent = cut.parentTriangle[piece];
        if (inPhong_[parent]) continue;
        const double e = std::isnan(pieces[piece].own) ? kUnbounded : pieces[piece].own;
        b.bound = std::max(b.bound, e);
        b.worst[parent] = std::max(b.worst[parent], e);
    }
    return b;
}

GouraudRefinement::CutParts GouraudRefinement::cutParts(const Subdivided& cut) const {
    const WindowTriangles cutWindow =
        windowTriangles(cut.mesh, in_.instance, in_.frame, in_.doubleSided);
    CutParts parts;
    parts.parentPieces.resize(triangles_);
    for (std::size_t piece = 0; piece < cut.parentTriangle.size(); ++piece) {
        const std::uint32_t parent = cut.parentTriangle[piece];
        DrawWork w;
        w.triangles = 1.0;
        w += cutWindow.work(piece, in_.frame.width, in_.frame.height);
        parts.parentPieces[parent] += w;
        (inPhong_[parent] ? parts.phong : parts.gouraud) += w;
        std::vector<std::uint32_t>& into =
            inPhong_[parent] ? parts.phongIndices : parts.gouraudIndices;
        into.insert(into.end(), cut.mesh.indices.begin() + 3 * piece,
                    cut.mesh.indices.begin() + 3 * piece + 3);
    }
    return parts;
}

// A parent whose pieces cost more in Gouraud than the parent whole in Phong goes to Phong;
// true if any did (then the cut is made again).
bool GouraudRefinement::moveDearParentsToPhong(const std::vector<DrawWork>& parentPieces) {
    bool moved = false;
    for (std::size_t t = 0; t < triangles_; ++t) {
        if (inPhong_[t]) continue;
        DrawWork w = parentPieces[t];
        w.vertices = kRunsPerPiece * w.triangles;
        if (cost_.ms(ShadingMode::Gouraud, w) > phongOn(t)) {
            inPhong_[t] = 1;
            levels_[t] = 1;
            moved = true;
        }
    }
    return moved;
}

Candidate GouraudRefinement::candidateOf(const Subdivided& cut, double bound,
                                         CutParts parts) const {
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
    const bool mixed = !parts.phongIndices.empty();
    parts.gouraud.vertices = vertexShaderRuns(mixed ? renumbered(std::move(parts.gouraudIndices))
                                                    : parts.gouraudIndices);
    parts.phong.vertices =
        mixed ? vertexShaderRuns(renumbered(std::move(parts.phongIndices))) : 0.0;
    parts.gouraud.draws = 1.0;
    parts.phong.draws = parts.phong.triangles > 0.0 ? 1.0 : 0.0;
    DrawingChoice drawing{ShadingMode::Gouraud, levels_, {}, true};
    if (std::find(inPhong_.begin(), inPhong_.end(), 1) != inPhong_.end()) drawing.phong = inPhong_;
    Candidate c;
    c.drawing = std::move(drawing);
    c.triangles = cut.mesh.triangleCount();
    c.largest = -1;
    c.bound = bound;
    c.costMs =
        cost_.ms(ShadingMode::Gouraud, parts.gouraud) + cost_.ms(ShadingMode::Phong, parts.phong);
    c.withinBudget = true;
    return c;
}

std::optional<Candidate> GouraudRefinement::run() {
    for (std::size_t t = 0; t < triangles_; ++t)
        if (!(in_.bounds[t].own < in_.within)) refineOrPhong(t, in_.bounds[t].own);
    // The pieces of the cut mesh are triangles Gouraud draws: each gets its own bound (its
    // corners carry Phong's interpolated normals), tighter than its parent's; a parent with
    // a piece over budget is cut more finely (or drawn in Phong), and the cut is bounded again.
    const dmat3 normalMatrix = instanceMatrices(in_.frame, in_.instance).normalEyeFromModel;
    // as withChoices cuts it
    const std::vector<char> facing = windowFacing(in_.mesh, in_.instance, in_.frame);
    for (int round = 0; round < 16; ++round) {
        if (!worthCutting()) break;
        const Subdivided cut =
            subdivide(in_.mesh, levels_, normalMatrix, samplesTexture(in_.scene, in_.mesh), facing);
        const std::vector<TriangleBound> pieces =
            boundPieces(in_.scene, cut.mesh, in_.instance, in_.frame, in_.options, in_.within,
                        {&in_.bounds, &cut.parentTriangle, &inPhong_});
        const PieceBounds b = worstPieces(cut, pieces);
        if (b.bound < in_.within) {
            // The pieces as cut, priced as drawn.
            CutParts parts = cutParts(cut);
            if (moveDearParentsToPhong(parts.parentPieces)) continue;
            return candidateOf(cut, b.bound, std::move(parts));
        }
        for (std::size_t t = 0; t < triangles_; ++t)
            if (!inPhong_[t] && !(b.worst[t] < in_.within)) refineOrPhong(t, b.worst[t]);
    }
    return std::nullopt;
}

} // namespace

double PrimitiveCost::ms(ShadingMode mode, const DrawWork& work) const {
    DrawShape shape = drawShape(scene, mesh, frame, mode);
    shape.work = work;
    return cost.drawMs(shape);
}

Candidate fewerTriangles(Mesh simplified, const Instance& instance, const PrimitiveCost& cost) {
    Candidate c;
    c.drawing.mode = ShadingMode::Phong;
    c.drawing.simplified = std::make_shared<const Mesh>(std::move(simplified));
    c.triangles = c.drawing.simplified->triangleCount();
    c.largest = -1;
    c.withinBudget = true;
    c.costMs = cost.ms(ShadingMode::Phong,
                       meshWork(*c.drawing.simplified, instance, cost.frame,
                                cost.scene.materialOf(cost.mesh).doubleSided, ShadingMode::Phong));
    return c;
}

std::optional<Candidate> refinedGouraud(const RefinementInput& in, const PrimitiveCost& cost,
                                        double bestMs) {
    return GouraudRefinement(in, cost, bestMs).run();
}

} // namespace shadelab::choice
