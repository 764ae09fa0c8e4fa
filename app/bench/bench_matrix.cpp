#include "bench/bench_matrix.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include <fmt/format.h>

#include "core/error.h"
#include "scene/procedural_scene.h"

namespace shadelab::bench {

std::string sizeText(Size size) { return fmt::format("{}x{}", size.width, size.height); }

ShadingMode parseMode(const std::string& text, const std::string& where) {
    for (ShadingMode mode : kAllShadingModes)
        if (text == toString(mode)) return mode;
    throw Error("{}: unknown mode '{}' (flat, gouraud, phong)", where, text);
}

render::BackendKind parseBackend(const std::string& text, const std::string& where) {
    const render::BackendKind kind = render::parseBackendName(text, where);
    if (kind == render::BackendKind::Exact)
        throw Error(
            "{}: 'exact' is the bench's reference, not a backend it measures (egl, egl:DRIVER, "
            "osmesa or cpu)",
            where);
    return kind;
}

Precision parsePrecision(const std::string& text, const std::string& where) {
    for (Precision precision : {Precision::Highp, Precision::Mediump})
        if (text == toString(precision)) return precision;
    throw Error("{}: unknown precision '{}' (highp, mediump)", where, text);
}

Interpolation parseInterpolation(const std::string& text, const std::string& where) {
    for (Interpolation interpolation : {Interpolation::Perspective, Interpolation::Screen})
        if (text == toString(interpolation)) return interpolation;
    throw Error("{}: unknown interpolation '{}' (perspective, screen)", where, text);
}

Size parseSize(const std::string& text, const std::string& where) {
    const auto number = [&](std::string_view digits) {
        int value = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (ec != std::errc() || end != digits.data() + digits.size() || value < 1 || value > 8192)
            throw Error("{}: '{}' is not WIDTHxHEIGHT (whole numbers from 1 to 8192)", where, text);
        return value;
    };
    const std::size_t x = text.find('x');
    if (x == std::string::npos) throw Error("{}: '{}' is not WIDTHxHEIGHT", where, text);
    const std::string_view view(text);
    return {number(view.substr(0, x)), number(view.substr(x + 1))};
}

std::vector<int> defaultTessellations(AnalyticSurface::Kind kind) {
    switch (kind) {
    case AnalyticSurface::Kind::Sphere:
    case AnalyticSurface::Kind::Torus:
        return {8, 16, 32, 64, 128, 256, 512, 1024};
    case AnalyticSurface::Kind::Plane:
        return {1, 2, 4, 8, 16, 32, 64, 128};
    case AnalyticSurface::Kind::Teapot:
        return {2, 4, 8, 16, 32, 64};
    }
    return {};
}

BenchScene benchScene(const std::string& name) {
    BenchScene scene;
    scene.name = name;
    // sphere-file, torus-file, teapot-file: the mesh as a file gives it (no procedural layout),
    // what --mode auto simplifies patch by patch (choice/patch_bound.h).
    const std::string shape =
        name.ends_with("-file") ? name.substr(0, name.size() - std::size("-file") + 1) : name;
    if (shape != name && (shape == "sphere" || shape == "torus" || shape == "teapot")) {
        scene = benchScene(shape);
        scene.name = name;
        scene.asFile = true;
        return scene;
    }
    if (name == "sphere")
        scene.kind = AnalyticSurface::Kind::Sphere;
    else if (name == "torus")
        scene.kind = AnalyticSurface::Kind::Torus;
    else if (name == "plane")
        scene.kind = AnalyticSurface::Kind::Plane;
    else if (name == "teapot")
        scene.kind = AnalyticSurface::Kind::Teapot;
    else if (name == "facet")
        scene.kind = AnalyticSurface::Kind::Plane;
    else if (name == "lights")
        scene.kind = AnalyticSurface::Kind::Sphere;
    else
        throw Error("--scenes: unknown scene '{}' (sphere, torus, plane, teapot, facet, lights, "
                    "sphere-file, torus-file, teapot-file)",
                    name);
    scene.tessellations = defaultTessellations(scene.kind);
    scene.interpolationStudy = name == "plane";
    if (name == "facet") {
        scene.textured = false;
        scene.distant = true;
        scene.tessellations = {1, 4};
    }
    if (name == "lights") {
        // The sphere with 1 to 8 lights, coarse (vertices few, fragments many) to fine (about
        // as many vertices as covered pixels at 800x600).
        scene.tessellations = {8, 64, 512};
        scene.lightCounts = {1, 2, 4, 8};
    }
    return scene;
}

BenchConfig fullConfig() {
    BenchConfig config;
    for (const char* name : {"sphere", "torus", "plane", "teapot", "facet", "lights"})
        config.scenes.push_back(benchScene(name));
    config.modes = {std::begin(kAllShadingModes), std::end(kAllShadingModes)};
    config.backends = {render::BackendKind::Egl, render::BackendKind::Osmesa,
                       render::BackendKind::Cpu};
    config.precisions = {Precision::Highp, Precision::Mediump};
    config.sizes = {{400, 300}, {800, 600}, {1920, 1080}};
    for (BenchScene& scene : config.scenes)
        if (scene.name == "torus" || scene.name == "teapot")
            scene.sizes = {{800, 600}, {1920, 1080}};
        else if (scene.name != "sphere")
            scene.sizes = {{800, 600}};
    config.budgets = {1, 2, 4, 8};
    return config;
}

BenchConfig quickConfig() {
    BenchConfig config;
    BenchScene sphere = benchScene("sphere");
    sphere.tessellations = {8, 16, 32, 64};
    BenchScene plane = benchScene("plane");
    plane.tessellations = {1, 4, 16};
    BenchScene facet = benchScene("facet");
    facet.tessellations = {1};
    BenchScene lights = benchScene("lights");
    lights.tessellations = {16};
    lights.lightCounts = {1, 4};
    config.scenes = {sphere, plane, facet, lights};
    config.modes = {std::begin(kAllShadingModes), std::end(kAllShadingModes)};
    config.backends = {render::BackendKind::Egl, render::BackendKind::Cpu};
    config.precisions = {Precision::Highp, Precision::Mediump};
    config.sizes = {{320, 240}};
    config.budgets = {2};
    config.frames = 8;
    config.cpuFrames = 2;
    config.warmup = 2;
    config.repeats = 2;
    config.quick = true;
    return config;
}

std::string BenchCell::modeName() const {
    return isAuto() ? std::string("auto") : std::string(toString(mode));
}

std::string BenchCell::label() const {
    const std::string shown = isAuto() ? fmt::format("auto {}", budget) : modeName();
    std::string text =
        fmt::format("{}:{} {} {} {} {}x{}", scene.name, tessellation, shown,
                    render::toString(backend), toString(precision), size.width, size.height);
    if (scene.interpolationStudy) text += fmt::format(" {}", toString(interpolation));
    if (lights != 1) text += fmt::format(" {} lights", lights);
    return text;
}

double matrixCellCount(const BenchConfig& config) {
    const bool anyGpu = std::any_of(config.backends.begin(), config.backends.end(), render::isGpu);
    const bool highp = std::find(config.precisions.begin(), config.precisions.end(),
                                 Precision::Highp) != config.precisions.end();
    const double autoBackends =
        anyGpu ? static_cast<double>(
                     std::count_if(config.backends.begin(), config.backends.end(), render::isGpu))
               : static_cast<double>(config.backends.size());
    double cells = 0.0;
    for (const BenchScene& scene : config.scenes) {
        const double perTessellation =
            static_cast<double>(sizesOf(scene, config).size()) *
            (static_cast<double>(config.backends.size()) *
                 static_cast<double>(config.precisions.size()) *
                 static_cast<double>(scene.lightCounts.size()) *
                 static_cast<double>(config.modes.size()) * (scene.interpolationStudy ? 2.0 : 1.0) +
             (highp ? autoBackends * static_cast<double>(config.budgets.size()) : 0.0));
        cells += static_cast<double>(scene.tessellations.size()) * perTessellation;
    }
    return cells;
}

void checkMatrixSize(const BenchConfig& config, const std::string& where) {
    for (const BenchScene& scene : config.scenes) {
        if (scene.tessellations.size() > 256)
            throw Error("{}: the {} has {} tessellations, more than the 256 a matrix may have",
                        where, scene.name, scene.tessellations.size());
        if (sizesOf(scene, config).size() > 64)
            throw Error("{}: the {} has {} sizes, more than the 64 a matrix may have", where,
                        scene.name, sizesOf(scene, config).size());
    }
    if (const double cells = matrixCellCount(config); cells > 100'000)
        throw Error("{}: a matrix of {:.0f} cells, more than the 100,000 a bench measures", where,
                    cells);
}

std::string BenchGroup::text() const { return fmt::format("{}:{}", scene, tessellation); }

BenchGroup groupOf(const BenchCell& cell) { return {cell.scene.name, cell.tessellation}; }

std::vector<BenchGroup> benchGroups(const BenchConfig& config) {
    std::vector<BenchGroup> groups;
    for (const BenchCell& cell : expandMatrix(config))
        if (groups.empty() || !(groups.back() == groupOf(cell))) groups.push_back(groupOf(cell));
    return groups;
}

std::vector<BenchCell> expandMatrix(const BenchConfig& config) {
    std::vector<BenchCell> cells;
    const bool anyGpu = std::any_of(config.backends.begin(), config.backends.end(), render::isGpu);
    const bool highp = std::find(config.precisions.begin(), config.precisions.end(),
                                 Precision::Highp) != config.precisions.end();
    for (const BenchScene& scene : config.scenes) {
        std::vector<Interpolation> interpolations{Interpolation::Perspective};
        if (scene.interpolationStudy) interpolations.push_back(Interpolation::Screen);
        for (int tessellation : scene.tessellations) {
            for (const Size& size : sizesOf(scene, config))
                for (render::BackendKind backend : config.backends)
                    for (Precision precision : config.precisions)
                        for (int lights : scene.lightCounts)
                            for (ShadingMode mode : config.modes)
                                for (Interpolation interpolation : interpolations)
                                    cells.push_back({scene, mode, tessellation, backend, precision,
                                                     interpolation, size, lights});
            // Auto cells after the modes of their group (a scene at a tessellation is measured
            // together), where a budget against Phong at highp can be kept.
            if (!highp) continue;
            for (const Size& size : sizesOf(scene, config))
                for (render::BackendKind backend : config.backends) {
                    if (anyGpu && !render::isGpu(backend)) continue;
                    for (int budget : config.budgets) {
                        BenchCell cell{scene,
                                       ShadingMode::Phong,
                                       tessellation,
                                       backend,
                                       Precision::Highp,
                                       Interpolation::Perspective,
                                       size,
                                       scene.lightCounts.empty() ? 1 : scene.lightCounts.front()};
                        cell.budget = budget;
                        cells.push_back(cell);
                    }
                }
        }
    }
    return cells;
}

const std::vector<Size>& sizesOf(const BenchScene& scene, const BenchConfig& config) {
    return scene.sizes.empty() ? config.sizes : scene.sizes;
}

RenderSettings cellSettings(const BenchCell& cell, const BenchConfig& config) {
    RenderSettings settings;
    settings.width = cell.size.width;
    settings.height = cell.size.height;
    settings.mode = cell.mode; // an auto cell: Phong, what its choice is measured against
    settings.precision = cell.precision;
    settings.interpolation = cell.interpolation;
    settings.shininess = config.shininess;
    settings.background = vec4(0.1f, 0.1f, 0.1f, 0.0f); // alpha 0: coverage is alpha > 0
    if (cell.scene.distant) {
        // 1000 radii away along the default framing direction, the field of view narrowed to
        // frame the plane (radius 2 sqrt 2) as the default camera would.
        const double radius = 2.0 * std::sqrt(2.0), distance = 1000.0 * radius;
        settings.eye = glm::normalize(dvec3(0.35, 0.45, 1.0)) * distance;
        settings.target = dvec3(0.0);
        settings.fovYDegrees = glm::degrees(2.0 * std::asin(1.1 * radius / distance));
        settings.znear = distance - 1.5 * radius;
        settings.zfar = distance + 1.5 * radius;
    } else if (cell.scene.kind == AnalyticSurface::Kind::Plane) {
        // The grazing view of the pixel suite's perspective case (tests/pixel).
        settings.eye = dvec3(0.0, 0.4, 2.2);
        settings.target = dvec3(0.0, 0.0, -0.5);
    }
    return settings;
}

Frame cellFrame(const Scene& framing, const BenchCell& cell, const BenchConfig& config) {
    Frame frame = resolveFrame(framing, cellSettings(cell, config));
    if (cell.scene.distant) {
        // The default light's direction from the scene's centre (up and to the left of the
        // camera), at infinity.
        for (LightEye& light : frame.lights)
            light.position = vec4(glm::normalize(vec3(-0.6f, 0.6f, 1.0f)), 0.0f);
    }
    lightsInARing(frame, framing, cell.lights);
    return frame;
}

Scene benchSceneAt(const BenchScene& scene, int tessellation) {
    ProceduralSpec spec;
    spec.kind = scene.kind;
    spec.tessellation = tessellation;
    Scene built = proceduralScene(spec);
    if (scene.asFile)
        for (Mesh& mesh : built.meshes)
            mesh.grid.reset();
    if (!scene.textured) {
        for (Material& material : built.materials)
            material.baseColorTexture = -1;
        built.textures.clear();
        built.images.clear();
    }
    return built;
}

Scene framingScene(const BenchScene& scene) {
    const int fine = scene.kind == AnalyticSurface::Kind::Teapot  ? 16
                     : scene.kind == AnalyticSurface::Kind::Plane ? 1
                                                                  : 256;
    return benchSceneAt(scene, fine);
}

} // namespace shadelab::bench
