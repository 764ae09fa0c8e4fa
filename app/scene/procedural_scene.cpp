#include "scene/procedural_scene.h"

#include <charconv>

#include <fmt/format.h>

#include "core/error.h"
#include "scene/procedural.h"

namespace shadelab {
namespace {

constexpr int kMaxTessellation = 4096;

// "64" or "64x32" -> (64, 32); "64" -> (64, 0).
bool parseCounts(std::string_view text, int& first, int& second) {
    const char* end = text.data() + text.size();
    auto [next, ec] = std::from_chars(text.data(), end, first);
    if (ec != std::errc()) return false;
    second = 0;
    if (next == end) return true;
    if (*next != 'x') return false;
    auto [last, ec2] = std::from_chars(next + 1, end, second);
    return ec2 == std::errc() && last == end;
}

} // namespace

ProceduralSpec parseProceduralSpec(const std::string& spec) {
    const auto fail = [&](const char* why) {
        return Error("--procedural '{}': {} (expected sphere:S[xR], torus:M[xN], plane:N, "
                     "teapot:N or cube)",
                     spec, why);
    };
    ProceduralSpec parsed;
    if (spec == "cube") {
        parsed.cube = true;
        return parsed;
    }
    const std::size_t colon = spec.find(':');
    if (colon == std::string::npos) throw fail("no tessellation");
    const std::string shape = spec.substr(0, colon);
    if (shape == "sphere")
        parsed.kind = AnalyticSurface::Kind::Sphere;
    else if (shape == "torus")
        parsed.kind = AnalyticSurface::Kind::Torus;
    else if (shape == "plane")
        parsed.kind = AnalyticSurface::Kind::Plane;
    else if (shape == "teapot")
        parsed.kind = AnalyticSurface::Kind::Teapot;
    else
        throw fail("unknown shape");
    if (!parseCounts(std::string_view(spec).substr(colon + 1), parsed.tessellation,
                     parsed.secondary))
        throw fail("the tessellation is not a number");
    const bool twoCounts =
        parsed.kind == AnalyticSurface::Kind::Sphere || parsed.kind == AnalyticSurface::Kind::Torus;
    if (!twoCounts && parsed.secondary != 0) throw fail("this shape takes one count");
    const int minimum = parsed.kind == AnalyticSurface::Kind::Plane    ? 1
                        : parsed.kind == AnalyticSurface::Kind::Teapot ? 2
                                                                       : 3;
    const int secondary = parsed.secondary != 0 ? parsed.secondary : parsed.tessellation / 2;
    if (parsed.tessellation < minimum || parsed.tessellation > kMaxTessellation ||
        (twoCounts && (secondary < (parsed.kind == AnalyticSurface::Kind::Sphere ? 2 : 3) ||
                       secondary > kMaxTessellation)))
        throw fail("a count is out of range");
    if (parsed.kind == AnalyticSurface::Kind::Teapot && parsed.tessellation > 512)
        throw fail("teapot:N takes N up to 512");
    return parsed;
}

std::string toString(const ProceduralSpec& spec) {
    if (spec.cube) return "cube";
    if (spec.kind == AnalyticSurface::Kind::Sphere || spec.kind == AnalyticSurface::Kind::Torus)
        return fmt::format("{}:{}x{}", toString(spec.kind), spec.tessellation,
                           spec.secondary != 0 ? spec.secondary : spec.tessellation / 2);
    return fmt::format("{}:{}", toString(spec.kind), spec.tessellation);
}

Scene proceduralScene(const ProceduralSpec& spec) {
    // The materials of the committed assets (app/tools/make_assets.cpp).
    Scene scene;
    Material material;
    Mesh mesh;
    const int secondary = spec.secondary != 0 ? spec.secondary : spec.tessellation / 2;
    if (spec.cube) {
        material.baseColorFactor = vec4(0.3f, 0.6f, 0.9f, 1.0f);
        mesh = procedural::cube(1.0f);
    } else {
        switch (spec.kind) {
        case AnalyticSurface::Kind::Sphere:
            material.baseColorFactor = vec4(0.9f, 0.45f, 0.2f, 1.0f);
            mesh = procedural::uvSphere(spec.tessellation, secondary);
            break;
        case AnalyticSurface::Kind::Torus:
            material.baseColorFactor = vec4(0.4f, 0.8f, 0.4f, 1.0f);
            mesh = procedural::torus(spec.tessellation, secondary, 1.0f, 0.35f);
            break;
        case AnalyticSurface::Kind::Plane: {
            mesh = procedural::plane(spec.tessellation, 2.0f);
            scene.images.push_back(procedural::checkerboard());
            Texture texture;
            texture.image = 0;
            texture.sampler.minFilter = 0x2703; // GL_LINEAR_MIPMAP_LINEAR, as the asset
            scene.textures.push_back(texture);
            material.baseColorTexture = 0;
            break;
        }
        case AnalyticSurface::Kind::Teapot:
            material.baseColorFactor = vec4(0.85f, 0.85f, 0.8f, 1.0f);
            mesh = procedural::teapot(spec.tessellation);
            break;
        }
    }
    material.name = mesh.name;
    scene.materials.push_back(material);
    mesh.material = 0;
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back({0, dmat4(1.0)});
    return scene;
}

} // namespace shadelab
