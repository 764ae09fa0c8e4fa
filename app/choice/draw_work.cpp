#include "choice/draw_work.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "shading/draw_plan.h"

namespace shadelab::choice {

DrawWork& DrawWork::operator+=(const DrawWork& other) {
    draws += other.draws;
    vertices += other.vertices;
    triangles += other.triangles;
    rasterised += other.rasterised;
    tiles += other.tiles;
    blocks += other.blocks;
    halves += other.halves;
    overlapped += other.overlapped;
    pixels += other.pixels;
    return *this;
}

namespace {
// Where the edge p q crosses the row y (p.y != q.y, y between them): the fraction along the edge
// first, so that corners far outside the image (a vertex just in front of the eye) give a
// finite x, not the product of two huge numbers.
double crossing(const dvec2& p, const dvec2& q, double y) {
    return p.x + (y - p.y) / (q.y - p.y) * (q.x - p.x);
}

// Clamped in double before the cast: a vertex just in front of the eye lands far outside.
int toInt(double v, double low, double high) { return static_cast<int>(std::clamp(v, low, high)); }

constexpr int kBlock = static_cast<int>(kBlockSize), kTile = static_cast<int>(kTileSize);

// A band of rows (a block's 4, a half's 2, a tile's 64) and the columns its rows cover.
struct Band {
    int index = -1, first = 0, last = -1;

    // The band's cells of `size` columns added to `count`; the band emptied.
    void close(int size, double& count) {
        if (index >= 0 && last >= first) count += last / size - first / size + 1;
        *this = {};
    }
    void extend(int row, int firstColumn, int lastColumn) {
        if (last < first) {
            first = firstColumn;
            last = lastColumn;
        } else {
            first = std::min(first, firstColumn);
            last = std::max(last, lastColumn);
        }
        index = row;
    }
};

// The pixels, 4 x 4 blocks, 4 x 2 halves and 64 x 64 tiles with a pixel centre inside, row by
// row from `firstRow` to `lastRow`.
void countCentres(const dvec2 corners[3], int firstRow, int lastRow, int width, DrawWork& work) {
    Band block, half, tile;
    for (int row = firstRow; row <= lastRow; ++row) {
        const double y = row + 0.5;
        double left = std::numeric_limits<double>::infinity(), right = -left;
        for (int e = 0; e < 3; ++e) {
            const dvec2 p = corners[e], q = corners[(e + 1) % 3];
            if ((p.y - y) * (q.y - y) > 0.0 || p.y == q.y) continue;
            const double x = crossing(p, q, y);
            left = std::min(left, x);
            right = std::max(right, x);
        }
        // Pixel centres x + 0.5 in [left, right).
        if (!(right > left)) continue;
        const int first = toInt(std::ceil(left - 0.5), 0.0, width);
        const int last = toInt(std::ceil(right - 0.5) - 1.0, -1.0, width - 1.0);
        if (last < first) continue;
        work.pixels += last - first + 1;
        if (row / kBlock != block.index) block.close(kBlock, work.blocks);
        if (row / 2 != half.index) half.close(kBlock, work.halves);
        if (row / kTile != tile.index) tile.close(kTile, work.tiles);
        block.extend(row / kBlock, first, last);
        half.extend(row / 2, first, last);
        tile.extend(row / kTile, first, last);
    }
    block.close(kBlock, work.blocks);
    half.close(kBlock, work.halves);
    tile.close(kTile, work.tiles);
}

// The 4 x 4 blocks it overlaps, added to work.overlapped: per band of 4 rows, its extent across
// between the band's edges (where it crosses them, and its corners inside).
void countOverlapped(const dvec2 corners[3], double lowY, double highY, int width, int height,
                     DrawWork& work) {
    const int firstBand = toInt(std::floor(lowY / kBlock), 0.0, height);
    const int lastBand = toInt(std::floor(highY / kBlock), -1.0, (height - 1) / kBlock);
    const int lastColumn = (width - 1) / kBlock;
    for (int band = firstBand; band <= lastBand; ++band) {
        const double top = std::max(lowY, double(band * kBlock)),
                     bottom = std::min(highY, double((band + 1) * kBlock));
        double left = std::numeric_limits<double>::infinity(), right = -left;
        for (int e = 0; e < 3; ++e) {
            const dvec2 p = corners[e], q = corners[(e + 1) % 3];
            if (p.y >= top && p.y <= bottom) {
                left = std::min(left, p.x);
                right = std::max(right, p.x);
            }
            if (p.y == q.y) continue;
            for (const double y : {top, bottom})
                if ((p.y - y) * (q.y - y) <= 0.0) {
                    const double x = crossing(p, q, y);
                    left = std::min(left, x);
                    right = std::max(right, x);
                }
        }
        if (!(right >= left)) continue;
        const int first = toInt(std::floor(left / kBlock), 0.0, width);
        const int last = toInt(std::floor(right / kBlock), -1.0, lastColumn);
        if (last >= first) work.overlapped += last - first + 1;
    }
}
} // namespace

DrawWork triangleWork(const dvec2& a, const dvec2& b, const dvec2& c, int width, int height) {
    DrawWork work;
    const double lowY = std::min({a.y, b.y, c.y}), highY = std::max({a.y, b.y, c.y});
    const double lowX = std::min({a.x, b.x, c.x}), highX = std::max({a.x, b.x, c.x});
    if (!std::isfinite(lowY) || !std::isfinite(highY) || !std::isfinite(lowX) ||
        !std::isfinite(highX))
        return work;
    if (highX < 0.0 || lowX > width || highY < 0.0 || lowY > height)
        return work; // off screen: culled
    work.rasterised = 1.0;
    // Pixel rows whose centre (y + 0.5) the triangle spans, within the image.
    const int firstRow = toInt(std::ceil(lowY - 0.5), 0.0, height);
    const int lastRow = toInt(std::ceil(highY - 0.5) - 1.0, -1.0, height - 1.0);
    const dvec2 corners[3] = {a, b, c};
    // A triangle inside one block (a fine mesh's, mostly) overlaps that block and its tile, and
    // covers no centre at all where it spans no row's: no walk.
    const bool oneBlock = std::floor(lowX / kBlockSize) == std::floor(highX / kBlockSize) &&
                          std::floor(lowY / kBlockSize) == std::floor(highY / kBlockSize);
    if (oneBlock && lastRow < firstRow) {
        work.tiles = 1.0;
        work.overlapped = 1.0;
        return work;
    }
    countCentres(corners, firstRow, lastRow, width, work);
    if (work.tiles == 0.0) work.tiles = 1.0; // binned into its tile, though it covers no centre
    if (oneBlock) {
        work.overlapped = 1.0;
        return work;
    }
    countOverlapped(corners, lowY, highY, width, height, work);
    return work;
}

double vertexShaderRuns(std::span<const std::uint32_t> indices) {
    constexpr std::size_t kSegment = 1024, kCache = 256;
    const std::size_t n = indices.size();
    if (n == 0) return 0.0;
    if (n <= kSegment) {
        const auto [low, high] = std::minmax_element(indices.begin(), indices.end());
        if (*high - *low <= n - 1) return static_cast<double>(*high - *low) + 1.0;
    }
    const std::size_t segment = kSegment - kSegment % 3;
    std::array<std::uint32_t, kCache> cache{};
    double runs = 0.0;
    for (std::size_t start = 0; start < n; start += segment) {
        cache.fill(~std::uint32_t{0});
        for (std::size_t i = start; i < std::min(n, start + segment); ++i) {
            const std::uint32_t index = indices[i];
            std::uint32_t& slot = cache[index % kCache];
            if (slot != index) {
                slot = index;
                runs += 1.0;
            }
        }
    }
    return runs;
}

WindowTriangles windowTriangles(const Mesh& mesh, const Instance& instance, const Frame& frame,
                                bool doubleSided) {
    const InstanceMatrices m = instanceMatrices(frame, instance);
    const dmat4 clipFromModel = frame.clipFromEye * m.eyeFromModel;
    WindowTriangles out;
    out.mesh = &mesh;
    const std::size_t n = mesh.triangleCount();
    out.drawn.assign(n, 0);
    out.vertices.resize(mesh.positions.size());
    // A vertex behind the eye plane (w <= 0) is marked NaN: its triangles are clipped, rare in
    // what auto draws, and not counted.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const dvec4 clip = clipFromModel * dvec4(dvec3(mesh.positions[v]), 1.0);
        out.vertices[v] = clip.w > 0.0 ? dvec2((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                                               (clip.y / clip.w + 1.0) * 0.5 * frame.height)
                                       : dvec2(nan);
    }
    for (std::size_t t = 0; t < n; ++t) {
        bool valid = true;
        for (int i = 0; i < 3; ++i)
            valid = valid && mesh.indices[3 * t + i] < out.vertices.size();
        if (!valid) continue;
        const std::array<dvec2, 3> s = out.corners(t);
        const double twice =
            (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
        if (!std::isfinite(twice)) continue;
        out.drawn[t] = doubleSided ? twice != 0.0 : (m.mirrored ? -twice : twice) > 0.0;
    }
    return out;
}

DrawWork WindowTriangles::work(std::size_t triangle, int width, int height) const {
    if (!drawn[triangle]) return {};
    const std::array<dvec2, 3> c = corners(triangle);
    return triangleWork(c[0], c[1], c[2], width, height);
}

DrawWork meshWork(const Mesh& mesh, const Instance& instance, const Frame& frame, bool doubleSided,
                  ShadingMode mode) {
    DrawWork work;
    const std::size_t n = mesh.triangleCount();
    work.draws = 1.0;
    work.triangles = static_cast<double>(n);
    work.vertices =
        mode == ShadingMode::Flat ? 3.0 * static_cast<double>(n) : vertexShaderRuns(mesh.indices);
    const WindowTriangles window = windowTriangles(mesh, instance, frame, doubleSided);
    for (std::size_t t = 0; t < n; ++t)
        if (window.drawn[t]) work += window.work(t, frame.width, frame.height);
    return work;
}

FrameWork frameWork(const Scene& scene, const Frame& frame) {
    FrameWork out;
    out.imagePixels = static_cast<double>(frame.width) * static_cast<double>(frame.height);
    for (const Draw& draw : planDraws(scene)) {
        DrawShape shape;
        shape.mode = drawMode(frame, draw);
        shape.lights = static_cast<int>(frame.lights.size());
        shape.textured = draw.textured;
        shape.work =
            meshWork(*draw.mesh, *draw.instance, frame, draw.material->doubleSided, shape.mode);
        out.draws.push_back(shape);
    }
    return out;
}

DrawShape drawShape(const Scene& scene, const Mesh& mesh, const Frame& frame, ShadingMode mode) {
    DrawShape shape;
    shape.mode = mode;
    shape.lights = static_cast<int>(frame.lights.size());
    shape.textured = drawIsTextured(mesh, scene.materialOf(mesh));
    return shape;
}

std::vector<DrawShape> choiceDraws(const Scene& scene, std::size_t instanceIndex,
                                   const Frame& frame, const DrawingChoice& choice) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    const bool doubleSided = scene.materialOf(mesh).doubleSided;
    std::vector<DrawShape> out;
    const auto add = [&](const Mesh& drawn, ShadingMode mode) {
        DrawShape shape = drawShape(scene, mesh, frame, mode);
        shape.work = meshWork(drawn, instance, frame, doubleSided, mode);
        out.push_back(shape);
    };
    if (choice.asGiven()) {
        add(mesh, choice.mode);
        return out;
    }
    const ChosenMeshes meshes = chosenMeshes(scene, instance, frame, choice);
    add(meshes.drawn, choice.mode);
    if (meshes.phongPart) add(*meshes.phongPart, ShadingMode::Phong);
    return out;
}

} // namespace shadelab::choice
