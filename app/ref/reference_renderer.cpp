#include "ref/reference_renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>
#include <memory>
#include <thread>
#include <type_traits>

#include "core/error.h"
#include "ref/clipping.h"
#include "ref/color_output.h"
#include "ref/fragment_shading.h"
#include "ref/half.h"
#include "ref/interpolation.h"
#include "ref/rasterizer.h"
#include "ref/texture_sampling.h"
#include "ref/viewport.h"
#include "shading/draw_plan.h"

namespace shadelab::ref {
namespace {

// Rows of the target one worker renders at a time; even, so 2x2 quads never straddle two.
constexpr int kTileRows = 16;
// Window coordinates stay within about 16384 pixels of the viewport (fixed point in int64).
constexpr double kGuardBandPixels = 16384.0;

struct DrawState {
    const Frame* frame = nullptr; // the frame in the draw's own mode (Frame::instanceModes)
    std::uint32_t instance = 0;   // index in Scene::instances
    const Material* material = nullptr;
    const TextureSampler* texture = nullptr; // null: untextured draw
    VaryingLayout layout;
    bool blend = false; // blended, depth writes off
};

template <typename T> struct RasterTriangle {
    CoverageSetup coverage;
    Plane<T> depth, oneOverW;
    std::uint32_t firstVarying = 0; // its varyings' planes in Scratch::planes
    glm::vec<3, T> flatLightWeighting{0};
    int state = 0;
    std::uint32_t sourceTriangle = 0; // the mesh's triangle it comes from (clipping may split it)
};

// Buffers one calling thread reuses from frame to frame: first touches of fresh pages cost
// more than the drawing of a small scene on this kind of machine.
template <typename T> struct Scratch {
    std::vector<RasterTriangle<T>> triangles;
    std::vector<Plane<T>> planes;
    std::vector<std::uint32_t> depthBuffer;
    std::vector<std::vector<std::uint32_t>> bins;
};

template <typename T> class Pipeline {
public:
    Pipeline(const Scene& scene, const Frame& frame, Scratch<T>& scratch, bool halfFragments,
             LodRule lod, RefStatistics* statistics, std::vector<PixelSource>* sources)
        : scene_(scene), frame_(frame), halfFragments_(halfFragments), lod_(lod),
          statistics_(statistics), triangles_(scratch.triangles), planes_(scratch.planes),
          depthBuffer_(scratch.depthBuffer), bins_(scratch.bins), sources_(sources) {
        if (sources_)
            sources_->assign(static_cast<std::size_t>(frame.width) * frame.height, PixelSource{});
        for (ShadingMode mode : kAllShadingModes) {
            Frame& copy = modeFrames_[static_cast<std::size_t>(mode)];
            copy = frame;
            copy.mode = mode;
        }
        triangles_.clear();
        planes_.clear();
        const int largest = std::max(frame.width, frame.height);
        guardBand_ = static_cast<T>(std::max(1.0, kGuardBandPixels / largest));
    }

    void drawInstance(const Draw& draw) {
        const Instance& instance = *draw.instance;
        const Mesh& mesh = *draw.mesh;
        if (mesh.indices.empty()) return;
        const Material& material = *draw.material;
        const Frame& drawFrame = modeFrames_[static_cast<std::size_t>(drawMode(frame_, draw))];
        const InstanceMatrices matrices = instanceMatrices(frame_, instance);
        const VertexStageOutput<T> vs = processVertices<T>(mesh, material, drawFrame, matrices);
        if (statistics_) countNonFiniteVertices(vs);

        DrawState state;
        state.frame = &drawFrame;
        state.instance = static_cast<std::uint32_t>(draw.instanceIndex);
        state.material = &material;
        state.layout = vs.layout;
        state.blend = draw.blended;
        if (draw.textured) state.texture = &textureFor(material.baseColorTexture);
        const int stateIndex = static_cast<int>(states_.size());
        states_.push_back(state);

        const bool cullBack = !material.doubleSided;
        const int varyingCount = vs.layout.count;
        for (std::size_t t = 0; t * 3 + 2 < vs.indices.size(); ++t) {
            const glm::vec<3, T> flat =
                vs.flatLightWeighting.empty() ? glm::vec<3, T>(0) : vs.flatLightWeighting[t];
            const ClipVertex<T>& a = vs.vertices[vs.indices[3 * t]];
            const ClipVertex<T>& b = vs.vertices[vs.indices[3 * t + 1]];
            const ClipVertex<T>& c = vs.vertices[vs.indices[3 * t + 2]];
            if (insideClipVolume(a, b, c, guardBand_)) {
                const WindowVertex<T> w[3] = {toWindow(a, frame_.width, frame_.height),
                                              toWindow(b, frame_.width, frame_.height),
                                              toWindow(c, frame_.width, frame_.height)};
                setupTriangle(w, flat, stateIndex, static_cast<std::uint32_t>(t), cullBack,
                              matrices.mirrored, varyingCount);
                continue;
            }
            const ClippedPolygon<T> polygon = clipTriangle(a, b, c, varyingCount, guardBand_);
            if (polygon.count < 3) continue;
            WindowVertex<T> window[kMaxClippedVertices];
            for (int i = 0; i < polygon.count; ++i)
                window[i] = toWindow(polygon.vertices[i], frame_.width, frame_.height);
            for (int i = 1; i + 1 < polygon.count; ++i) {
                const WindowVertex<T> w[3] = {window[0], window[i], window[i + 1]};
                setupTriangle(w, flat, stateIndex, static_cast<std::uint32_t>(t), cullBack,
                              matrices.mirrored, varyingCount);
            }
        }
    }

    Image finish(int threadCount) {
        const int width = frame_.width, height = frame_.height;
        const std::size_t pixels = static_cast<std::size_t>(width) * height;
        Image image(width, height, writeColor(glm::vec<4, T>(frame_.background)));
        colorBuffer_ = reinterpret_cast<Rgba8*>(image.data()); // Rgba8 is 4 bytes, RGBA
        depthBuffer_.assign(pixels, depthValue(T(1)));

        // Bin triangles by tile row, in draw order.
        const int tileCount = (height + kTileRows - 1) / kTileRows;
        bins_.resize(static_cast<std::size_t>(tileCount));
        for (auto& bin : bins_)
            bin.clear();
        for (std::size_t i = 0; i < triangles_.size(); ++i) {
            const CoverageSetup& c = triangles_[i].coverage;
            for (int tile = c.minY / kTileRows; tile <= c.maxY / kTileRows; ++tile)
                bins_[static_cast<std::size_t>(tile)].push_back(static_cast<std::uint32_t>(i));
        }
        std::atomic<int> nextTile{0};
        std::atomic<std::size_t> fragments{0}, nonFinite{0};
        const auto worker = [&] {
            FragmentCounts counts;
            for (int tile = nextTile++; tile < tileCount; tile = nextTile++)
                for (std::uint32_t i : bins_[static_cast<std::size_t>(tile)])
                    rasterizeTriangle(triangles_[i], tile * kTileRows,
                                      std::min(height, (tile + 1) * kTileRows), counts);
            fragments += counts.fragments;
            nonFinite += counts.nonFinite;
        };
        const int workers = std::clamp(threadCount, 1, std::max(1, tileCount));
        std::vector<std::thread> pool;
        for (int i = 1; i < workers; ++i)
            pool.emplace_back(worker);
        worker();
        for (std::thread& thread : pool)
            thread.join();

        colorBuffer_ = nullptr;
        if (statistics_) {
            statistics_->fragments += fragments;
            statistics_->nonFiniteFragments += nonFinite;
        }
        return image;
    }

private:
    struct FragmentCounts {
        std::size_t fragments = 0, nonFinite = 0;
    };

    std::uint32_t depthValue(T zWindow) const {
        return frame_.floatDepth ? toDepthFloat(zWindow) : toDepth24(zWindow);
    }

    void countNonFiniteVertices(const VertexStageOutput<T>& vs) {
        const auto finite = [](T x) { return std::isfinite(x); };
        for (const ClipVertex<T>& v : vs.vertices) {
            bool ok = finite(v.positionClip.x) && finite(v.positionClip.y) &&
                      finite(v.positionClip.z) && finite(v.positionClip.w);
            for (int k = 0; k < vs.layout.count; ++k)
                ok = ok && finite(v.varyings[k]);
            if (!ok) ++statistics_->nonFiniteVertices;
        }
        for (const glm::vec<3, T>& c : vs.flatLightWeighting)
            if (!finite(c.x) || !finite(c.y) || !finite(c.z)) ++statistics_->nonFiniteVertices;
    }

    const TextureSampler& textureFor(int textureIndex) {
        auto& slot = textures_[textureIndex];
        if (!slot) {
            const Texture& texture = scene_.textures[textureIndex];
            slot = std::make_unique<TextureSampler>(scene_.images[texture.image], texture.sampler,
                                                    lod_);
        }
        return *slot;
    }

    void setupTriangle(const WindowVertex<T> (&v)[3], const glm::vec<3, T>& flatLightWeighting,
                       int stateIndex, std::uint32_t sourceTriangle, bool cullBack, bool mirrored,
                       int varyingCount) {
        const T x[3] = {v[0].positionWindow.x, v[1].positionWindow.x, v[2].positionWindow.x};
        const T y[3] = {v[0].positionWindow.y, v[1].positionWindow.y, v[2].positionWindow.y};
        const std::optional<CoverageSetup> coverage =
            setupCoverage(x, y, frame_.width, frame_.height);
        if (!coverage) return;
        // Front faces are counter-clockwise, clockwise under a mirroring transform (glFrontFace).
        const bool front = coverage->counterClockwise != mirrored;
        if (cullBack && !front) return;

        RasterTriangle<T> tri;
        tri.coverage = *coverage;
        tri.flatLightWeighting = flatLightWeighting;
        tri.state = stateIndex;
        tri.sourceTriangle = sourceTriangle;
        const PlaneSetup<T> planes(v[0].positionWindow, v[1].positionWindow, v[2].positionWindow);
        if (!std::isfinite(planes.oneOverArea)) return; // snapped area > 0, float area 0
        const auto plane = [&](T a, T b, T c) { return planes.plane(a, b, c); };
        tri.depth = plane(v[0].positionWindow.z, v[1].positionWindow.z, v[2].positionWindow.z);
        const bool perspective = frame_.interpolation == Interpolation::Perspective;
        tri.oneOverW = plane(v[0].oneOverW, v[1].oneOverW, v[2].oneOverW);
        tri.firstVarying = static_cast<std::uint32_t>(planes_.size());
        for (int k = 0; k < varyingCount; ++k) {
            if (perspective)
                planes_.push_back(plane(v[0].varyings[k] * v[0].oneOverW,
                                        v[1].varyings[k] * v[1].oneOverW,
                                        v[2].varyings[k] * v[2].oneOverW));
            else
                planes_.push_back(plane(v[0].varyings[k], v[1].varyings[k], v[2].varyings[k]));
        }
        triangles_.push_back(tri);
    }

    // Interpolated varyings at the centre of pixel (x, y).
    void interpolate(const RasterTriangle<T>& tri, int count, int x, int y, T* out) const {
        const Plane<T>* varyings = planes_.data() + tri.firstVarying;
        if (frame_.interpolation == Interpolation::Perspective) {
            const T w = T(1) / tri.oneOverW.at(x, y);
            for (int k = 0; k < count; ++k)
                out[k] = varyings[k].at(x, y) * w;
        } else {
            for (int k = 0; k < count; ++k)
                out[k] = varyings[k].at(x, y);
        }
    }

    void rasterizeTriangle(const RasterTriangle<T>& tri, int rowBegin, int rowEnd,
                           FragmentCounts& counts) {
        const CoverageSetup& c = tri.coverage;
        const int yBegin = std::max(c.minY, rowBegin) & ~1, yEnd = std::min(c.maxY + 1, rowEnd);
        for (int qy = yBegin; qy < yEnd; qy += 2) {
            // Pixels of the quad row outside the rows or columns this call draws.
            unsigned rowMask = 0xF;
            if (qy < rowBegin || qy < c.minY) rowMask &= ~0x3u;
            if (qy + 1 >= yEnd) rowMask &= ~0xCu;
            rasterizeQuadRow(tri, qy, rowMask, counts);
        }
    }

    // The triangle's 2x2 quads on the row of quads at qy, pixels outside `rowMask` left alone.
    void rasterizeQuadRow(const RasterTriangle<T>& tri, int qy, unsigned rowMask,
                          FragmentCounts& counts) {
        const CoverageSetup& c = tri.coverage;
        const DrawState& state = states_[static_cast<std::size_t>(tri.state)];
        const int xBegin = c.minX & ~1, xEnd = c.maxX + 1;
        // The edge functions at the quad's pixel 0, stepped two pixels at a time.
        std::int64_t edgeAt[3];
        for (int e = 0; e < 3; ++e)
            edgeAt[e] = c.edges[e].at(xBegin, qy);
        for (int qx = xBegin; qx < xEnd; qx += 2) {
            // The 2x2 quad: 0 (qx, qy), 1 (qx+1, qy), 2 (qx, qy+1), 3 (qx+1, qy+1).
            unsigned mask = rowMask;
            if (qx < c.minX) mask &= ~0x5u;
            if (qx + 1 >= xEnd) mask &= ~0xAu;
            mask &= coveredInQuad(c, edgeAt);
            if (!mask) continue;
            std::optional<T> lambda;
            T quadUv[4][2] = {};
            if (state.texture) lambda = quadTexcoords(tri, state, qx, qy, quadUv);
            for (int k = 0; k < 4; ++k)
                if (mask & (1u << k))
                    drawFragment(tri, state, qx + (k & 1), qy + (k >> 1), quadUv[k], lambda,
                                 counts);
        }
    }

    // The quad's pixels inside all three edges, from the edge functions at its pixel 0; steps
    // `edgeAt` on to the next quad.
    static unsigned coveredInQuad(const CoverageSetup& c, std::int64_t (&edgeAt)[3]) {
        unsigned mask = 0xF;
        for (int e = 0; e < 3; ++e) {
            const std::int64_t e0 = edgeAt[e], e1 = e0 + c.edges[e].stepX;
            const std::int64_t e2 = e0 + c.edges[e].stepY, e3 = e1 + c.edges[e].stepY;
            mask &=
                (e0 > 0 ? 1u : 0u) | (e1 > 0 ? 2u : 0u) | (e2 > 0 ? 4u : 0u) | (e3 > 0 ? 8u : 0u);
            edgeAt[e] = e0 + 2 * c.edges[e].stepX;
        }
        return mask;
    }

    // Texture coordinates at all four pixels, covered or not (helpers), and one level of
    // detail for the quad from the differences to pixel 0 (returned).
    T quadTexcoords(const RasterTriangle<T>& tri, const DrawState& state, int qx, int qy,
                    T (&quadUv)[4][2]) const {
        const int at = state.layout.texcoord;
        for (int k = 0; k < 4; ++k) {
            T v[kMaxVaryings];
            interpolate(tri, state.layout.count, qx + (k & 1), qy + (k >> 1), v);
            quadUv[k][0] = v[at];
            quadUv[k][1] = v[at + 1];
        }
        return state.texture->levelOfDetail(
            quadUv[1][0] - quadUv[0][0], quadUv[1][1] - quadUv[0][1], quadUv[2][0] - quadUv[0][0],
            quadUv[2][1] - quadUv[0][1]);
    }

    // Pixel (px, py) of the triangle: the depth test, the fragment shaded, its colour written
    // or blended. `uv` and `lambda`: its texture coordinates and its quad's level of detail.
    void drawFragment(const RasterTriangle<T>& tri, const DrawState& state, int px, int py,
                      const T (&uv)[2], const std::optional<T>& lambda, FragmentCounts& counts) {
        const int width = frame_.width;
        const std::size_t index = static_cast<std::size_t>(py) * width + px;
        // GL's row 0 is the bottom; an Image's row 0 is the top.
        Rgba8& pixel = colorBuffer_[static_cast<std::size_t>(frame_.height - 1 - py) * width + px];
        const std::uint32_t depth = depthValue(tri.depth.at(px, py));
        if (!(depth < depthBuffer_[index])) return; // GL_LESS
        T varyings[kMaxVaryings];
        interpolate(tri, state.layout.count, px, py, varyings);
        FragmentInput<T> in;
        in.varyings = varyings;
        in.flatLightWeighting = tri.flatLightWeighting;
        if (state.texture) in.textureColor = state.texture->sample(uv[0], uv[1], *lambda);
        const std::optional<glm::vec<4, T>> color = shade(state, in);
        if (!color) return; // discarded
        ++counts.fragments;
        if (!std::isfinite(color->r) || !std::isfinite(color->g) || !std::isfinite(color->b) ||
            !std::isfinite(color->a))
            ++counts.nonFinite;
        if (state.blend) {
            pixel = blendColor(*color, pixel);
        } else {
            pixel = writeColor(*color);
            depthBuffer_[index] = depth;
        }
        if (sources_)
            (*sources_)[static_cast<std::size_t>(frame_.height - 1 - py) * width + px] = {
                state.instance, tri.sourceTriangle};
    }

    std::optional<glm::vec<4, T>> shade(const DrawState& state, const FragmentInput<T>& in) const {
        if constexpr (std::is_same_v<T, float>) {
            if (halfFragments_) {
                HalfFragmentInput half;
                half.varyings = in.varyings;
                half.flatLightWeighting = in.flatLightWeighting;
                half.textureColor = in.textureColor;
                return shadeFragmentHalf(*state.frame, *state.material, state.layout, half);
            }
        }
        return shadeFragment(*state.frame, *state.material, state.layout, in);
    }

    const Scene& scene_;
    const Frame& frame_;
    // frame_ in each mode, by ShadingMode, for frames that choose a mode per instance: the
    // draws' states point at them until the last triangle is shaded.
    std::array<Frame, std::size(kAllShadingModes)> modeFrames_;
    bool halfFragments_ = false;
    LodRule lod_ = LodRule::Llvmpipe;
    RefStatistics* statistics_ = nullptr;
    T guardBand_;
    std::vector<DrawState> states_;
    std::vector<RasterTriangle<T>>& triangles_;
    std::vector<Plane<T>>& planes_;
    std::vector<std::uint32_t>& depthBuffer_; // 24-bit unorm, GL rows: row 0 at the bottom
    std::vector<std::vector<std::uint32_t>>& bins_;
    std::map<int, std::unique_ptr<TextureSampler>> textures_;
    Rgba8* colorBuffer_ = nullptr;                // the Image being drawn, rows top to bottom
    std::vector<PixelSource>* sources_ = nullptr; // RefOptions::sources, rows top to bottom
};

template <typename T>
Image render(const Scene& scene, const Frame& frame, int threads, bool halfFragments,
             const RefOptions& options) {
    thread_local Scratch<T> scratch;
    Pipeline<T> pipeline(scene, frame, scratch, halfFragments, options.textureLod,
                         options.statistics, options.sources);
    // shading/draw_plan.h's order, which gpu::Renderer follows too.
    for (const Draw& draw : planDraws(scene))
        pipeline.drawInstance(draw);
    return pipeline.finish(threads);
}

} // namespace

Image renderReference(const Scene& scene, const Frame& frame, const RefOptions& options) {
    if (frame.width <= 0 || frame.height <= 0) throw Error("--size must be positive");
    int threads = options.threads;
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (options.precision != RefPrecision::Double)
        return render<float>(scene, frame, threads, options.precision == RefPrecision::Half,
                             options);
    return render<double>(scene, frame, threads, false, options);
}

} // namespace shadelab::ref
