#include "cli/render_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <vector>

#include "cli/option_lists.h"
#include "core/error.h"
#include "core/image.h"
#include "core/suggest.h"
#include "core/text.h"
#include "gpu/shader_files.h"
#include "scene/builtin_scene.h"
#include "scene/gltf_loader.h"
#include "scene/procedural_scene.h"

namespace shadelab::cli {
namespace {

std::vector<double> parseNumbers(const std::string& option, const std::string& text,
                                 std::size_t minCount, std::size_t maxCount, const char* form) {
    std::vector<double> values;
    const char* p = text.data();
    const char* end = p + text.size();
    while (p <= end) {
        const char* comma = std::find(p, end, ',');
        double value = 0.0;
        auto [stop, ec] = std::from_chars(p, comma, value);
        if (ec != std::errc() || stop != comma || !std::isfinite(value))
            throw Error("{} '{}': expected {} (finite numbers separated by commas)", option, text,
                        form);
        values.push_back(value);
        p = comma + 1;
    }
    if (values.size() < minCount || values.size() > maxCount)
        throw Error("{} '{}': expected {}", option, text, form);
    return values;
}

dvec3 parseVec3(const std::string& option, const std::string& text) {
    const auto v = parseNumbers(option, text, 3, 3, "X,Y,Z");
    return {v[0], v[1], v[2]};
}

vec3 parseColor(const std::string& option, const std::string& text) {
    const auto v = parseNumbers(option, text, 3, 3, "R,G,B");
    for (double c : v)
        if (c < 0.0) throw Error("{} '{}': colour components must not be negative", option, text);
    return vec3(dvec3(v[0], v[1], v[2]));
}

} // namespace

void addModeOption(CLI::App& command, std::string& mode) {
    command
        .add_option(
            "--mode", mode,
            "shading mode: flat, gouraud, phong, all (the three), or auto (per primitive the "
            "cheapest drawing within --max-error of phong)")
        ->check(oneOf({"flat", "gouraud", "phong", "all", "auto"}))
        ->capture_default_str();
}

std::vector<ShadingMode> parseModes(const std::string& mode) {
    if (mode == "all") return {std::begin(kAllShadingModes), std::end(kAllShadingModes)};
    if (mode == "flat") return {ShadingMode::Flat};
    if (mode == "gouraud") return {ShadingMode::Gouraud};
    return {ShadingMode::Phong};
}

namespace {

// MODEL or --procedural: what is drawn.
void addSceneSourceOptions(CLI::App& command, RenderOptions& o) {
    // One model: a second is a mistake, not an override (the other options' last one wins).
    command
        .add_option("MODEL", o.model, "glTF 2.0 file (.gltf or .glb); none: the built-in sphere")
        ->type_name("FILE")
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    command.add_option("--procedural", o.procedural,
                       "instead of MODEL, a scene from a formula: sphere:S[xR], torus:M[xN], "
                       "plane:N (textured), teapot:N or cube");
}

// --backend, --samples and --reference-precision: which headless renderer draws, and how.
void addBackendOptions(CLI::App& command, RenderOptions& o, const std::string& backendHelp) {
    command.add_option("--backend", o.backend, backendHelp)
        ->check(oneOf(render::backendNames()))
        ->capture_default_str();
    command.add_option("--samples", o.samples,
                       "the exact backend's N x N ray-cast samples per pixel (default 4)");
    command
        .add_option("--reference-precision", o.referencePrecision,
                    "the cpu backend's arithmetic: double (default, accurate), float, or half "
                    "(float, with the fragment shader in IEEE half, as a mediump GPU computes)")
        ->check(oneOf({"double", "float", "half"}));
}

// --size and the camera: --eye ... --camera, and --scene.
void addViewOptions(CLI::App& command, RenderOptions& o) {
    command.add_option("--size", o.size, "image size WxH")->capture_default_str();
    command.add_option("--eye", o.eye, "camera position X,Y,Z (world); default: frames the scene");
    command.add_option("--target", o.target, "point looked at X,Y,Z; default: the scene's centre");
    command.add_option("--view-direction", o.viewDirection,
                       "without --eye, frame the scene from direction X,Y,Z (target to camera); "
                       "default 0.35,0.45,1");
    command.add_option("--up", o.up, "up direction X,Y,Z; default 0,1,0");
    command.add_option("--fov", o.fov, "vertical field of view in degrees")->capture_default_str();
    command.add_option("--near", o.znear, "near plane distance; default: fits the scene");
    command.add_option("--far", o.zfar, "far plane distance; default: fits the scene");
    command.add_option("--camera", o.camera, "use the scene's N-th glTF camera (node order)");
    command.add_option("--scene", o.scene, "draw the file's scene N instead of its default");
}

// The light, the material's exponent and the clear colour.
void addLightOptions(CLI::App& command, RenderOptions& o) {
    command.add_option("--light", o.light, "point light X,Y,Z in eye space (uLightPosition)");
    command.add_option("--ambient", o.ambient, "ambient light colour R,G,B; default 0.1,0.1,0.1");
    command.add_option("--diffuse", o.diffuse, "diffuse light colour R,G,B; default 0.7,0.7,0.7");
    command.add_option("--specular", o.specular,
                       "specular light colour R,G,B; default 0.7,0.7,0.7");
    command.add_option("--shininess", o.shininess, "Phong exponent alpha")->capture_default_str();
    command
        .add_option("--lights", o.lights,
                    "the one light as N lights (1 to 16) in a ring about the view axis, each "
                    "1/N of its diffuse (the bench's lights study)")
        ->capture_default_str();
    command.add_option("--background", o.background,
                       "clear colour R,G,B[,A]; default 0.1,0.1,0.1,1");
}

// --normals, --precision, --interpolation and --specular-guard: how the shading is computed.
void addShadingOptions(CLI::App& command, RenderOptions& o) {
    command.add_option("--normals", o.normals, "vertex normals: file, averaged or face")
        ->check(oneOf({"file", "averaged", "face"}))
        ->capture_default_str();
    command
        .add_option("--precision", o.precision,
                    "fragment float precision: highp, or mediump as the lecture declares")
        ->check(oneOf({"highp", "mediump"}))
        ->capture_default_str();
    command
        .add_option("--interpolation", o.interpolation,
                    "varyings across a triangle: perspective (GL's) or screen (the lecture's "
                    "perspective distortion)")
        ->check(oneOf({"perspective", "screen"}))
        ->capture_default_str();
    command.add_flag("--specular-guard", o.specularGuard,
                     "no specular where N.L <= 0 (the lecture adds it behind the surface too)");
    // The lecture's experiments ("why normalise?", each reflection component alone).
    command.add_flag("--renormalize", o.renormalize,
                     "Phong: make the interpolated normal unit length before lighting (the "
                     "lecture's code does not)");
    command
        .add_option("--light-terms", o.lightTerms,
                    "the reflection components summed: any of ambient, diffuse, specular")
        ->capture_default_str();
}

// --depth (headless only) and --shaders: the framebuffer's depth and the program's source.
void addPipelineOptions(CLI::App& command, RenderOptions& o, DrawTarget target) {
    if (target == DrawTarget::Headless)
        command
            .add_option("--depth", o.depth, "depth buffer: 24 (unorm, default) or float (32-bit)")
            ->check(oneOf({"24", "float"}))
            ->capture_default_str();
    command
        .add_option("--shaders", o.shaders,
                    "read the shader files from DIR (an edited copy of shaders/), not the "
                    "built-in ones")
        ->type_name("DIR");
}

} // namespace

// In this order: --help lists them so, and the completion scripts follow it.
void addRenderOptions(CLI::App& command, RenderOptions& o, DrawTarget target,
                      const std::string& backendHelp) {
    addSceneSourceOptions(command, o);
    if (target == DrawTarget::Headless) addBackendOptions(command, o, backendHelp);
    addViewOptions(command, o);
    addLightOptions(command, o);
    addShadingOptions(command, o);
    addPipelineOptions(command, o, target);
}

namespace {

// --size WxH, held to the limit every backend has.
void setImageSize(const RenderOptions& o, RenderSettings& s) {
    const auto x = o.size.find('x');
    int width = 0, height = 0;
    const char* begin = o.size.data();
    const char* end = begin + o.size.size();
    const bool ok = x != std::string::npos &&
                    std::from_chars(begin, begin + x, width).ptr == begin + x &&
                    std::from_chars(begin + x + 1, end, height).ptr == end;
    if (!ok || width <= 0 || height <= 0)
        throw Error("--size '{}': expected WIDTHxHEIGHT, two positive integers", o.size);
    checkImageSize(width, height, "--size"); // the same limit on every backend
    s.width = width;
    s.height = height;
}

// --eye, --target, --view-direction, --up, --fov, --near, --far and --camera.
void setCamera(const RenderOptions& o, RenderSettings& s) {
    if (o.eye) s.eye = parseVec3("--eye", *o.eye);
    if (o.target) s.target = parseVec3("--target", *o.target);
    if (o.viewDirection) {
        if (o.eye)
            throw Error("--view-direction {}: give --eye or --view-direction, not both",
                        *o.viewDirection);
        s.viewDirection = parseVec3("--view-direction", *o.viewDirection);
        if (glm::length(*s.viewDirection) == 0.0)
            throw Error("--view-direction '{}': must not be zero", *o.viewDirection);
    }
    if (o.up) {
        s.up = parseVec3("--up", *o.up);
        if (glm::length(s.up) == 0.0) throw Error("--up '{}': must not be zero", *o.up);
    }
    if (!(o.fov > 0.0 && o.fov < 180.0))
        throw Error("--fov {}: must be between 0 and 180 degrees", o.fov);
    s.fovYDegrees = o.fov;
    if (o.znear && !(*o.znear > 0.0 && std::isfinite(*o.znear)))
        throw Error("--near {}: must be a positive distance", *o.znear);
    if (o.zfar && !(std::isfinite(*o.zfar) && *o.zfar > o.znear.value_or(0.0)))
        throw Error("--far {}: must be finite and beyond --near", *o.zfar);
    s.znear = o.znear;
    s.zfar = o.zfar;
    s.camera = o.camera;
}

// --light, --ambient, --diffuse, --specular, --shininess and --lights.
void setLighting(const RenderOptions& o, RenderSettings& s) {
    if (o.light) s.lightPositionEye = vec3(parseVec3("--light", *o.light));
    if (o.ambient) s.ambient = parseColor("--ambient", *o.ambient);
    if (o.diffuse) s.diffuse = parseColor("--diffuse", *o.diffuse);
    if (o.specular) s.specular = parseColor("--specular", *o.specular);
    if (!std::isfinite(o.shininess) || o.shininess < 0.0)
        throw Error("--shininess {}: must be a finite number >= 0", o.shininess);
    s.shininess = static_cast<float>(o.shininess);
    if (o.lights < 1 || o.lights > 16)
        throw Error("--lights {}: must be between 1 and 16", o.lights);
    s.lights = o.lights;
}

// --background R,G,B[,A], each within 0..1 (alpha 1 when left out).
vec4 parseBackground(const std::string& text) {
    const auto v = parseNumbers("--background", text, 3, 4, "R,G,B or R,G,B,A");
    for (double c : v)
        if (c < 0.0 || c > 1.0)
            throw Error("--background '{}': components must be within 0..1", text);
    return vec4(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
                v.size() == 4 ? static_cast<float>(v[3]) : 1.0f);
}

} // namespace

RenderSettings toSettings(const RenderOptions& o) {
    RenderSettings s;
    setImageSize(o, s);
    setCamera(o, s);
    setLighting(o, s);
    if (o.background) s.background = parseBackground(*o.background);
    s.normals = o.normals == "averaged" ? NormalSource::Averaged
                : o.normals == "face"   ? NormalSource::Face
                                        : NormalSource::File;
    s.precision = o.precision == "mediump" ? Precision::Mediump : Precision::Highp;
    s.interpolation =
        o.interpolation == "screen" ? Interpolation::Screen : Interpolation::Perspective;
    s.specularGuard = o.specularGuard;
    s.renormalizeNormal = o.renormalize;
    s.ambientTerm = s.diffuseTerm = s.specularTerm = false;
    const std::vector<std::string> terms = splitList(o.lightTerms);
    if (terms.empty())
        throw Error("--light-terms '{}': name at least one of ambient, diffuse, specular",
                    o.lightTerms);
    for (const std::string& term : terms) {
        if (term == "ambient")
            s.ambientTerm = true;
        else if (term == "diffuse")
            s.diffuseTerm = true;
        else if (term == "specular")
            s.specularTerm = true;
        else
            throw Error("--light-terms '{}': {}", o.lightTerms,
                        notOneOf(term, {"ambient", "diffuse", "specular"}));
    }
    s.floatDepth = o.depth == "float";
    if (o.shaders) gpu::useShaderDirectory(*o.shaders);
    return s;
}

BackendKind toBackend(const RenderOptions& o) {
    return render::parseBackendName(o.backend, "--backend");
}

ref::RefOptions toReferenceOptions(const RenderOptions& o) {
    ref::RefOptions options;
    const std::string precision = o.referencePrecision.value_or("double");
    options.precision = precision == "float"  ? ref::RefPrecision::Float
                        : precision == "half" ? ref::RefPrecision::Half
                                              : ref::RefPrecision::Double;
    return options;
}

BackendOptions toBackendOptions(const RenderOptions& o, const std::vector<BackendKind>& drawnBy) {
    const auto drawsWith = [&](BackendKind kind) {
        return std::find(drawnBy.begin(), drawnBy.end(), kind) != drawnBy.end();
    };
    const std::string backends =
        drawnBy.size() == 1 ? std::string("--backend ") + render::toString(drawnBy[0])
                            : fmt::format("--backend {} --against {}", render::toString(drawnBy[0]),
                                          render::toString(drawnBy[1]));
    if (o.samples && !drawsWith(BackendKind::Exact))
        throw Error(
            "--samples {}: only the exact backend takes samples, and {} does not draw with it",
            *o.samples, backends);
    if (o.referencePrecision && !drawsWith(BackendKind::Cpu))
        throw Error(
            "--reference-precision {}: only the cpu backend has it, and {} does not draw with it",
            *o.referencePrecision, backends);
    const int samples = o.samples.value_or(4);
    if (samples < 1 || samples > 64)
        throw Error("--samples {}: must be between 1 and 64 (samples per pixel side)", samples);
    BackendOptions options;
    options.reference = toReferenceOptions(o);
    options.exact.samplesPerAxis = samples;
    return options;
}

Scene loadScene(const RenderOptions& o) {
    if (o.procedural) {
        if (!o.model.empty())
            throw Error("--procedural {}: give a MODEL or --procedural, not both", *o.procedural);
        return proceduralScene(*o.procedural);
    }
    if (o.model.empty()) return builtinScene();
    GltfLoadOptions load;
    if (o.scene) load.scene = *o.scene;
    LoadedScene loaded = loadGltf(o.model, load);
    for (const std::string& warning : loaded.warnings)
        std::cerr << "shadelab: warning: " << printable(warning) << '\n';
    return std::move(loaded.scene);
}

} // namespace shadelab::cli
