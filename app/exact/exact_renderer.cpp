#include "exact/exact_renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "core/error.h"
#include "exact/surfaces.h"
#include "exact/teapot_intersector.h"
#include "ref/color_output.h"
#include "ref/texture_sampling.h"
#include "ref/vertex_processing.h"
#include "shading/draw_plan.h"
#include "shading/lighting.h"
#include "shading/surface.h"

namespace shadelab::exact {
namespace {

constexpr int kNearest = 0x2600, kLinear = 0x2601;

// What one instance needs per ray, resolved once per frame.
struct PreparedInstance {
    AnalyticSurface surface;
    const Material* material = nullptr;
    const ref::TextureSampler* texture = nullptr; // null: untextured
    std::optional<dvec4> vertexColor; // COLOR_0, the same at every vertex (requireAnalyticSurfaces)
    dmat4 modelFromEye{1.0};
    dmat3 normalEyeFromModel{1.0};
};

// A hit of one instance, on the eye-space ray's parameter.
struct EyeHit {
    double t = 0.0;
    int instance = 0;
    dvec3 normalModel{0.0};
    dvec2 texcoord{0.0};
};

struct SampleResult {
    dvec4 color{0.0}; // clamped to [0, 1], as the colour buffer stores it
    bool covered = false;
    double specular = 0.0;
};

// Rec. 709 luminance, the weights of an sRGB display's primaries.
double luminance(const dvec3& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

dvec4 clamp01(const dvec4& c) { return glm::clamp(c, dvec4(0.0), dvec4(1.0)); }

class ExactPipeline {
public:
    ExactPipeline(const Scene& scene, const Frame& frame) : frame_(frame), specularOnly_(frame) {
        // The specular part of the same lighting function: no ambient, no diffuse.
        specularOnly_.ambient = vec3(0.0f);
        for (LightEye& light : specularOnly_.lights)
            light.diffuse = vec3(0.0f);
        eyeFromClip_ = glm::inverse(frame.clipFromEye);
        background_ = clamp01(dvec4(frame.background));

        for (const Instance& instance : scene.instances) {
            const Mesh& mesh = scene.meshes[static_cast<std::size_t>(instance.mesh)];
            const InstanceMatrices matrices = instanceMatrices(frame, instance);
            PreparedInstance prepared;
            prepared.surface = *mesh.surface;
            prepared.material = &scene.materialOf(mesh);
            prepared.modelFromEye = glm::inverse(matrices.eyeFromModel);
            prepared.normalEyeFromModel = matrices.normalEyeFromModel;
            if (!mesh.colors.empty()) prepared.vertexColor = dvec4(mesh.colors.front());
            if (drawIsTextured(mesh, *prepared.material))
                prepared.texture = &textureFor(scene, prepared.material->baseColorTexture);
            if (prepared.surface.kind == AnalyticSurface::Kind::Teapot)
                teapot_ = &TeapotIntersector::shared();
            instances_.push_back(prepared);
        }
    }

    // The N x N samples of pixel (x, y), y = 0 the top row.
    void shadePixel(int x, int y, int samplesPerAxis, dvec4& color, double& coverage,
                    double& specular) const {
        const int n = samplesPerAxis;
        const double width = frame_.width, height = frame_.height;
        const int rowFromBottom = frame_.height - 1 - y; // GL's window y grows upwards
        dvec4 colorSum(0.0);
        int covered = 0;
        double specularSum = 0.0;
        for (int j = 0; j < n; ++j) {
            const double yWindow = rowFromBottom + (j + 0.5) / n;
            for (int i = 0; i < n; ++i) {
                const double xWindow = x + (i + 0.5) / n;
                const SampleResult sample =
                    traceSample(2.0 * xWindow / width - 1.0, 2.0 * yWindow / height - 1.0);
                colorSum += sample.color;
                covered += sample.covered ? 1 : 0;
                specularSum += sample.specular;
            }
        }
        const double count = static_cast<double>(n) * n;
        color = colorSum / count;
        coverage = covered / count;
        specular = specularSum / count;
    }

private:
    const ref::TextureSampler& textureFor(const Scene& scene, int textureIndex) {
        for (const auto& [index, sampler] : textures_)
            if (index == textureIndex) return *sampler;
        const Texture& texture = scene.textures[static_cast<std::size_t>(textureIndex)];
        // The texture itself, reconstructed as the sampler magnifies it (bilinear unless it
        // asks for NEAREST) on the base level: supersampling, not a mipmap, does the
        // averaging over the pixel.
        Sampler baseLevel = texture.sampler;
        baseLevel.magFilter = texture.sampler.magFilter == kNearest ? kNearest : kLinear;
        baseLevel.minFilter = baseLevel.magFilter;
        textures_.emplace_back(
            textureIndex, std::make_unique<ref::TextureSampler>(
                              scene.images[static_cast<std::size_t>(texture.image)], baseLevel));
        return *textures_.back().second;
    }

    void intersectInstance(const PreparedInstance& instance, const RayModel& rayModel, double tMin,
                           double tMax, HitList& hits) const {
        switch (instance.surface.kind) {
        case AnalyticSurface::Kind::Sphere:
            intersectSphere(instance.surface, rayModel, tMin, tMax, hits);
            break;
        case AnalyticSurface::Kind::Torus:
            intersectTorus(instance.surface, rayModel, tMin, tMax, hits);
            break;
        case AnalyticSurface::Kind::Plane:
            intersectPlane(instance.surface, rayModel, tMin, tMax, hits);
            break;
        case AnalyticSurface::Kind::Teapot:
            // Behind an opaque, culled surface's nearest front crossing nothing shows.
            teapot_->intersect(rayModel, tMin, tMax, hits,
                               instance.material->alphaMode == AlphaMode::Opaque &&
                                   !instance.material->doubleSided);
            break;
        }
    }

    struct EyeRay {
        dvec3 origin, direction; // unit direction
    };

    // The camera ray through NDC (xNdc, yNdc), in eye space.
    EyeRay eyeRay(double xNdc, double yNdc) const {
        // Unproject the near plane and the middle of the depth range: for a perspective, an
        // orthographic and an infinite perspective projection alike, both are finite points.
        const dvec4 nearH = eyeFromClip_ * dvec4(xNdc, yNdc, -1.0, 1.0);
        const dvec4 midH = eyeFromClip_ * dvec4(xNdc, yNdc, 0.0, 1.0);
        const dvec3 originEye = dvec3(nearH) / nearH.w;
        const dvec3 directionEye = glm::normalize(dvec3(midH) / midH.w - originEye);
        return {originEye, directionEye};
    }

    // Every instance's hits between tNear and tFar along the eye ray, in depth order.
    NearestHits<EyeHit> hitsAlong(const EyeRay& ray, double tNear, double tFar) const {
        NearestHits<EyeHit> eyeHits;
        HitList modelHits;
        for (std::size_t k = 0; k < instances_.size(); ++k) {
            const PreparedInstance& instance = instances_[k];
            const dvec3 originModel = dvec3(instance.modelFromEye * dvec4(ray.origin, 1.0));
            const dvec3 directionModel = dmat3(instance.modelFromEye) * ray.direction;
            // t along the eye ray is t along this model-space ray (the map is affine);
            // with the direction made unit, distances scale by its length.
            const double scale = glm::length(directionModel);
            if (!(scale > 0.0)) continue;
            modelHits.clear();
            intersectInstance(instance, {originModel, directionModel / scale}, tNear * scale,
                              tFar * scale, modelHits);
            for (int h = 0; h < modelHits.size(); ++h)
                eyeHits.insert({modelHits[h].t / scale, static_cast<int>(k),
                                modelHits[h].normalModel, modelHits[h].texcoord});
        }
        return eyeHits;
    }

    struct LitHit {
        dvec4 color;
        dvec3 positionEye, normalEye;
    };

    // The lit colour of a hit, or nothing where it is culled or discarded.
    std::optional<LitHit> litHit(const EyeHit& hit, const EyeRay& ray) const {
        const PreparedInstance& instance = instances_[static_cast<std::size_t>(hit.instance)];
        const Material& material = *instance.material;
        const dvec3 normalEye = glm::normalize(instance.normalEyeFromModel * hit.normalModel);
        // Back faces: culled unless double-sided, and then lit with the same normal, as
        // the GPU path does (no flip towards the eye).
        if (!material.doubleSided && glm::dot(normalEye, ray.direction) > 0.0) return std::nullopt;

        // surface.glsl's sampleTexelColor(), the one material function (shading/surface.h).
        std::optional<dvec4> texture;
        if (instance.texture)
            texture = dvec4(instance.texture->sample(hit.texcoord.x, hit.texcoord.y,
                                                     -std::numeric_limits<double>::infinity()));
        const std::optional<dvec4> texelColor =
            sampleTexelColor(material, texture, instance.vertexColor);
        if (!texelColor) return std::nullopt; // MASK discards
        const dvec4& texel = *texelColor;

        const dvec3 positionEye = ray.origin + hit.t * ray.direction;
        const dvec3 lightWeighting = phongLightWeighting(positionEye, normalEye, frame_);
        return LitHit{clamp01(dvec4(lightWeighting * dvec3(texel), texel.a)), positionEye,
                      normalEye};
    }

    // One camera ray through NDC (xNdc, yNdc): every instance's hits in depth order, then the
    // first that survives culling and alpha, as GL's depth test would keep it.
    SampleResult traceSample(double xNdc, double yNdc) const {
        const EyeRay ray = eyeRay(xNdc, yNdc);
        SampleResult result;
        result.color = background_;
        // GL clips to znear <= -z_eye <= zfar.
        if (!(ray.direction.z < 0.0)) return result;
        const double tNear = (frame_.znear + ray.origin.z) / -ray.direction.z;
        const double tFar = (frame_.zfar + ray.origin.z) / -ray.direction.z;
        const NearestHits<EyeHit> eyeHits = hitsAlong(ray, tNear, tFar);

        // Blended hits in front of the first opaque one, nearest first.
        std::array<dvec4, NearestHits<EyeHit>::kCapacity> blended;
        int blendedCount = 0;
        for (int h = 0; h < eyeHits.size(); ++h) {
            const std::optional<LitHit> lit = litHit(eyeHits[h], ray);
            if (!lit) continue;
            if (!result.covered) {
                result.covered = true;
                result.specular =
                    luminance(phongLightWeighting(lit->positionEye, lit->normalEye, specularOnly_));
            }
            const PreparedInstance& instance =
                instances_[static_cast<std::size_t>(eyeHits[h].instance)];
            if (instance.material->alphaMode == AlphaMode::Blend) {
                blended[static_cast<std::size_t>(blendedCount++)] = lit->color;
                continue;
            }
            result.color = lit->color;
            break;
        }
        blendBackToFront(blended, blendedCount, result.color);
        return result;
    }

    // Back to front, GL's SRC_ALPHA, ONE_MINUS_SRC_ALPHA (colour) and ONE,
    // ONE_MINUS_SRC_ALPHA (alpha), in exact arithmetic.
    static void blendBackToFront(const std::array<dvec4, NearestHits<EyeHit>::kCapacity>& blended,
                                 int blendedCount, dvec4& color) {
        for (int b = blendedCount - 1; b >= 0; --b) {
            const dvec4& source = blended[static_cast<std::size_t>(b)];
            const dvec4 destination = color;
            color = dvec4(dvec3(source) * source.a + dvec3(destination) * (1.0 - source.a),
                          source.a + destination.a * (1.0 - source.a));
        }
    }

    const Frame& frame_;
    Frame specularOnly_;
    dmat4 eyeFromClip_{1.0};
    dvec4 background_{0.0};
    std::vector<PreparedInstance> instances_;
    std::vector<std::pair<int, std::unique_ptr<ref::TextureSampler>>> textures_;
    const TeapotIntersector* teapot_ = nullptr;
};

} // namespace

void requireAnalyticSurfaces(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes) {
        if (!mesh.surface)
            throw Error("--backend exact: mesh '{}' has no analytic surface; exact renders "
                        "--procedural scenes (sphere, torus, plane, teapot)",
                        mesh.name);
        // COLOR_0 exists only at the vertices of a tessellation; on the true surface a colour
        // is defined only where it is the same at every vertex (a tint). A varying one has no
        // exact value between the vertices, so it is refused rather than guessed.
        for (const vec4& color : mesh.colors)
            if (color != mesh.colors.front())
                throw Error(
                    "--backend exact: mesh '{}' has a COLOR_0 that varies from vertex to vertex; "
                    "exact draws vertex colours only where they are the same at every vertex",
                    mesh.name);
    }
}

ExactResult renderExactDetailed(const Scene& scene, const Frame& frame,
                                const ExactOptions& options) {
    requireAnalyticSurfaces(scene);
    if (frame.width <= 0 || frame.height <= 0) throw Error("--size must be positive");
    if (options.samplesPerAxis < 1 || options.samplesPerAxis > 64)
        throw Error("--samples {}: the exact backend takes 1 to 64 samples per axis",
                    options.samplesPerAxis);
    const ExactPipeline pipeline(scene, frame);

    const int width = frame.width, height = frame.height;
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    ExactResult result;
    result.color = Image(width, height);
    result.coverage.assign(pixels, 0.0f);
    result.specular.assign(pixels, 0.0f);

    // Rows go to whichever thread asks next; each pixel depends on nothing but its samples, so
    // the bytes do not depend on the number of threads.
    std::atomic<int> nextRow{0};
    const auto worker = [&] {
        for (int y = nextRow++; y < height; y = nextRow++)
            for (int x = 0; x < width; ++x) {
                dvec4 color;
                double coverage = 0.0, specular = 0.0;
                pipeline.shadePixel(x, y, options.samplesPerAxis, color, coverage, specular);
                result.color.set(x, y, ref::writeColor(color));
                const std::size_t index = static_cast<std::size_t>(y) * width + x;
                result.coverage[index] = static_cast<float>(coverage);
                result.specular[index] = static_cast<float>(specular);
            }
    };
    int threads = options.threads;
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::clamp(threads, 1, height);
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i)
        pool.emplace_back(worker);
    worker();
    for (std::thread& thread : pool)
        thread.join();
    return result;
}

Image renderExact(const Scene& scene, const Frame& frame, const ExactOptions& options) {
    return renderExactDetailed(scene, frame, options).color;
}

} // namespace shadelab::exact
