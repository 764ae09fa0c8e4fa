#include "bench/bench_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/ranges.h>

#include <fmt/format.h>

#include "bench/bench_figures.h"
#include "bench/cost_fit.h"
#include "core/statistics.h"

namespace shadelab::bench {
namespace fs = std::filesystem;
namespace {

const BenchScene* sceneNamed(const BenchConfig& config, const std::string& name) {
    for (const BenchScene& scene : config.scenes)
        if (scene.name == name) return &scene;
    return nullptr;
}

bool hasMode(const BenchConfig& config, ShadingMode mode) {
    return std::find(config.modes.begin(), config.modes.end(), mode) != config.modes.end();
}

// The shown cell of a scene, mode and tessellation (bench_run.h's isShown).
const BenchRow* shownRow(const BenchResults& results, const std::string& scene, ShadingMode mode,
                         int tessellation, Interpolation interpolation = Interpolation::Perspective,
                         std::optional<int> lights = std::nullopt) {
    const BenchConfig& c = results.config;
    const BenchScene* shown = sceneNamed(c, scene);
    return findRow(results, scene, mode, tessellation, shownBackend(c), shownPrecision(c),
                   referenceSize(c), interpolation,
                   lights.value_or(shown ? shownLightCount(*shown) : 1));
}

// 1. At which tessellation Gouraud's error falls under Phong's at the coarsest level, over
// the whole footprint and in the highlight.
std::string gouraudAgainstPhong(const BenchResults& results, const BenchScene& sphere) {
    const int coarsest = sphere.tessellations.front();
    const BenchRow* phong = shownRow(results, sphere.name, ShadingMode::Phong, coarsest);
    if (!phong) return "";
    const auto firstBelow = [&](double Accuracy::*metric) -> const BenchRow* {
        for (int t : sphere.tessellations) {
            const BenchRow* gouraud = shownRow(results, sphere.name, ShadingMode::Gouraud, t);
            if (gouraud && gouraud->accuracy.*metric < phong->accuracy.*metric) return gouraud;
        }
        return nullptr;
    };
    const auto verdict = [&](const BenchRow* gouraud, double Accuracy::*metric) {
        if (!gouraud)
            return fmt::format(
                "stays above it up to the finest tessellation measured ({} segments)",
                sphere.tessellations.back());
        // Frame times of two tessellations are two groups: compared only where one shard
        // measured both (docs/usage.md, "The bench in shards").
        const std::string times =
            results.sameMeasurement(*gouraud, *phong)
                ? fmt::format(", {:.2f} ms a frame against Phong's {:.2f} ms",
                              gouraud->timing.medianMs, phong->timing.medianMs)
                : std::string(", frame times not compared: measured in different shards");
        return fmt::format("gets under it at **{} segments** ({:.2f}; {}x the triangles{})",
                           gouraud->cell.tessellation, gouraud->accuracy.*metric,
                           gouraud->triangles / std::max<std::size_t>(phong->triangles, 1), times);
    };
    return fmt::format(
        "- **Gouraud against Phong.** On the shiny sphere (shininess {}), Phong at the coarsest "
        "tessellation, {} segments, is {:.2f} steps RMS from the exact image over the sphere and "
        "{:.2f} in the highlight. Over the sphere, Gouraud {}. In the highlight, Gouraud {}. "
        "(The whole-sphere figure includes the polygonal silhouette, which is the same for "
        "every mode.)\n",
        results.config.shininess, coarsest, phong->accuracy.rmse, phong->accuracy.highlightRmse,
        verdict(firstBelow(&Accuracy::rmse), &Accuracy::rmse),
        verdict(firstBelow(&Accuracy::highlightRmse), &Accuracy::highlightRmse));
}

// 2. What Phong costs over Gouraud per fragment on llvmpipe: at the largest size, where the
// fragments dominate, per tessellation; the median of the ratios.
struct PhongCostFigures {
    Size largest;
    std::vector<int> tessellations; // those with both frames
    // Phong's frame over Gouraud's; the nanoseconds Phong adds per covered pixel.
    std::vector<double> ratios, extraNs;
};

std::optional<PhongCostFigures> phongCostFigures(const BenchResults& results,
                                                 const BenchScene& sphere) {
    const BenchConfig& c = results.config;
    if (c.sizes.empty()) return std::nullopt;
    PhongCostFigures f;
    f.largest = *std::max_element(c.sizes.begin(), c.sizes.end(), [](Size a, Size b) {
        return a.width * a.height < b.width * b.height;
    });
    for (int t : sphere.tessellations) {
        const BenchRow* g = findRow(results, sphere.name, ShadingMode::Gouraud, t, shownBackend(c),
                                    shownPrecision(c), f.largest);
        const BenchRow* p = findRow(results, sphere.name, ShadingMode::Phong, t, shownBackend(c),
                                    shownPrecision(c), f.largest);
        if (!g || !p || g->timing.medianMs <= 0.0 || p->coveredPixels == 0) continue;
        f.tessellations.push_back(t);
        f.ratios.push_back(p->timing.medianMs / g->timing.medianMs);
        f.extraNs.push_back((p->timing.medianMs - g->timing.medianMs) * 1e6 /
                            static_cast<double>(p->coveredPixels));
    }
    if (f.ratios.empty()) return std::nullopt;
    return f;
}

std::string phongCostText(const BenchConfig& c, const BenchScene& sphere,
                          const PhongCostFigures& f) {
    std::string perTessellation;
    for (std::size_t i = 0; i < f.ratios.size(); ++i)
        perTessellation += fmt::format("{}{}: {:.2f}x", perTessellation.empty() ? "" : ", ",
                                       f.tessellations[i], f.ratios[i]);
    return fmt::format(
        "- **What Phong costs.** On {} at {}, a Phong frame takes a median **{:.2f}x** a Gouraud "
        "frame of the same sphere (per tessellation: {}), about **{:.1f} ns more per covered "
        "pixel** (median). Phong evaluates the lighting per fragment, Gouraud per vertex, so the "
        "ratio {} as the tessellation rises from {} to {} ({:.2f}x to {:.2f}x).\n",
        render::toString(shownBackend(c)), sizeText(f.largest), median(f.ratios), perTessellation,
        median(f.extraNs), f.ratios.back() < f.ratios.front() ? "narrows" : "does not narrow",
        sphere.tessellations.front(), sphere.tessellations.back(), f.ratios.front(),
        f.ratios.back());
}

// 3. How error falls with subdivision: the exponent k of error ~ n^-k between the coarsest
// level and the one before the error stops falling by more than 10%.
struct ErrorFall {
    ShadingMode mode{};
    std::vector<std::pair<int, double>> points; // tessellation, RMS error; at least two
    std::size_t last = 1;                       // the points[0..last] the exponent is fitted on
    double k = 0.0;
    double interiorAtFinest = 0.0; // the finest level's error over fully covered pixels
    bool levelsOff() const { return last + 1 < points.size(); }
};

std::vector<ErrorFall> errorFalls(const BenchResults& results, const BenchScene& sphere) {
    std::vector<ErrorFall> falls;
    for (ShadingMode mode : results.config.modes) {
        ErrorFall f;
        f.mode = mode;
        for (int t : sphere.tessellations)
            if (const BenchRow* row = shownRow(results, sphere.name, mode, t))
                f.points.emplace_back(t, row->accuracy.rmse);
        if (f.points.size() < 2) continue;
        const auto& points = f.points;
        while (f.last + 1 < points.size() &&
               points[f.last + 1].second < 0.9 * points[f.last].second)
            ++f.last;
        f.k = -std::log(points[f.last].second / points[0].second) /
              std::log(static_cast<double>(points[f.last].first) / points[0].first);
        const BenchRow* finest = shownRow(results, sphere.name, mode, sphere.tessellations.back());
        f.interiorAtFinest = finest ? finest->accuracy.interiorRmse : 0.0;
        falls.push_back(std::move(f));
    }
    return falls;
}

std::string errorBySubdivisionText(const BenchScene& sphere, const std::vector<ErrorFall>& falls) {
    std::string text = fmt::format("- **Error by subdivision** ({}, RMS steps from the exact image "
                                   "at each tessellation):\n",
                                   sphere.name);
    for (const ErrorFall& f : falls) {
        std::string values;
        for (const auto& [t, rmse] : f.points)
            values += fmt::format("{}{}: {:.2f}", values.empty() ? "" : ", ", t, rmse);
        text += fmt::format(
            "  - {}: {}; from {} to {} segments the error goes as n^-{:.2f}{}.\n", toString(f.mode),
            values, f.points[0].first, f.points[f.last].first, f.k,
            f.levelsOff() ? fmt::format(", then levels off near {:.2f}: what is left is mostly "
                                        "the silhouette (a rasterised pixel is in or out, the "
                                        "exact one partly covered); on fully covered pixels "
                                        "the finest level is {:.2f} RMS",
                                        f.points.back().second, f.interiorAtFinest)
                          : "");
    }
    return text;
}

// 4. Where flat is exact: the untextured facet under a distant light and viewer.
std::string flatExact(const BenchResults& results) {
    const BenchScene* facet = sceneNamed(results.config, "facet");
    const BenchScene* sphere = sceneNamed(results.config, "sphere");
    if (!facet || !hasMode(results.config, ShadingMode::Flat) ||
        !hasMode(results.config, ShadingMode::Phong))
        return "";
    const int t = facet->tessellations.front();
    const BenchRow* flat = shownRow(results, facet->name, ShadingMode::Flat, t);
    const BenchRow* phong = shownRow(results, facet->name, ShadingMode::Phong, t);
    if (!flat || !phong) return "";
    std::string text = fmt::format(
        "- **Where flat is exact.** A flat facet (the untextured plane, {} quad(s) per side) lit "
        "by a directional light and seen from 1000 radii away: flat is {:.2f} steps RMS from the "
        "exact image (max {:.0f}), Phong {:.2f} (max {:.0f}): the same, because N, L and V are "
        "constant over the face, so the one colour per face is the true one.",
        t, flat->accuracy.interiorRmse, flat->accuracy.interiorMaxError,
        phong->accuracy.interiorRmse, phong->accuracy.interiorMaxError);
    if (sphere) {
        const BenchRow* flatSphere =
            shownRow(results, sphere->name, ShadingMode::Flat, sphere->tessellations.back());
        if (flatSphere)
            text += fmt::format(
                " On the curved sphere with a near light, flat is still {:.2f} steps RMS "
                "off at {} segments.",
                flatSphere->accuracy.interiorRmse, sphere->tessellations.back());
    }
    return text + " (Errors here are over fully covered pixels.)\n";
}

// 5. Perspective distortion on the textured plane.
std::string perspectiveDistortion(const BenchResults& results) {
    const BenchScene* plane = sceneNamed(results.config, "plane");
    if (!plane || !hasMode(results.config, ShadingMode::Phong)) return "";
    std::string screen, perspective;
    for (int t : plane->tessellations) {
        const BenchRow* s =
            shownRow(results, plane->name, ShadingMode::Phong, t, Interpolation::Screen);
        const BenchRow* p =
            shownRow(results, plane->name, ShadingMode::Phong, t, Interpolation::Perspective);
        if (!s || !p) continue;
        screen += fmt::format("{}{}: {:.2f}", screen.empty() ? "" : ", ", t, s->accuracy.rmse);
        perspective +=
            fmt::format("{}{}: {:.2f}", perspective.empty() ? "" : ", ", t, p->accuracy.rmse);
    }
    if (screen.empty()) return "";
    return fmt::format(
        "- **Perspective distortion** (the textured plane at a grazing angle, Phong, RMS "
        "steps by quads per side). Screen-space interpolation: {}. Perspective-correct: "
        "{}. Subdividing is the lecture's remedy for the screen-space error; the "
        "perspective-correct error that remains is texture filtering (GL's trilinear "
        "mipmaps against the exact image's supersampled base level).\n",
        screen, perspective);
}

// 6. mediump: llvmpipe's real fp16 and the CPU's half emulation against exact, on the
// finest sphere (where the tessellation's own error is smallest); and what it costs.
struct MediumpErrors {
    render::BackendKind backend{};
    const BenchRow* highp = nullptr;
    const BenchRow* mediump = nullptr;
};

struct MediumpFigures {
    Size size; // the reference size, of the errors
    int finest = 0;
    std::vector<MediumpErrors> errors; // by backend, where both precisions were measured
    // mediump's frame over highp's: every GPU cell; Phong on the sphere at the largest size.
    std::vector<double> costRatios, phongRatios;
    Size largest;
};

std::optional<MediumpFigures> mediumpFigures(const BenchResults& results,
                                             const BenchScene& sphere) {
    const BenchConfig& c = results.config;
    const auto has = [&](Precision p) {
        return std::find(c.precisions.begin(), c.precisions.end(), p) != c.precisions.end();
    };
    if (!has(Precision::Mediump) || !has(Precision::Highp) || !hasMode(c, ShadingMode::Phong))
        return std::nullopt;
    MediumpFigures f;
    f.size = referenceSize(c);
    f.finest = sphere.tessellations.back();
    for (render::BackendKind backend : c.backends) {
        const BenchRow* h = findRow(results, sphere.name, ShadingMode::Phong, f.finest, backend,
                                    Precision::Highp, f.size);
        const BenchRow* m = findRow(results, sphere.name, ShadingMode::Phong, f.finest, backend,
                                    Precision::Mediump, f.size);
        if (h && m) f.errors.push_back({backend, h, m});
    }
    for (const BenchRow& m : results.rows) {
        if (m.cell.precision != Precision::Mediump || m.cell.backend == render::BackendKind::Cpu ||
            m.cell.isAuto())
            continue;
        const BenchRow* h =
            findRow(results, m.cell.scene.name, m.cell.mode, m.cell.tessellation, m.cell.backend,
                    Precision::Highp, m.cell.size, m.cell.interpolation, m.cell.lights);
        if (h && h->timing.medianMs > 0.0)
            f.costRatios.push_back(m.timing.medianMs / h->timing.medianMs);
    }
    // Where the fragments dominate: Phong at the largest size.
    f.largest = c.sizes.empty() ? Size{} : c.sizes.front();
    for (Size s : c.sizes)
        if (s.width * s.height > f.largest.width * f.largest.height) f.largest = s;
    for (int t : sphere.tessellations) {
        const BenchRow* h = findRow(results, sphere.name, ShadingMode::Phong, t, shownBackend(c),
                                    Precision::Highp, f.largest);
        const BenchRow* m = findRow(results, sphere.name, ShadingMode::Phong, t, shownBackend(c),
                                    Precision::Mediump, f.largest);
        if (h && m && h->timing.medianMs > 0.0)
            f.phongRatios.push_back(m->timing.medianMs / h->timing.medianMs);
    }
    return f;
}

std::string mediumpText(const BenchConfig& c, const MediumpFigures& f) {
    std::string errors;
    for (const MediumpErrors& e : f.errors) {
        const BenchRow *h = e.highp, *m = e.mediump;
        errors += fmt::format(
            "{}{} {}: {:.2f} RMS (max {:.0f}) on fully covered pixels against highp's "
            "{:.2f} (max {:.0f}), {:.2f} against {:.2f} in the highlight",
            errors.empty() ? "" : "; ", render::toString(e.backend),
            e.backend == render::BackendKind::Cpu ? "half emulation" : "mediump (real fp16)",
            m->accuracy.interiorRmse, m->accuracy.interiorMaxError, h->accuracy.interiorRmse,
            h->accuracy.interiorMaxError, m->accuracy.highlightRmse, h->accuracy.highlightRmse);
    }
    if (errors.empty()) return "";
    std::string text = fmt::format("- **mediump** (Phong sphere, {} segments, {}): {}.", f.finest,
                                   sizeText(f.size), errors);
    if (!f.costRatios.empty()) {
        const double ratio = median(f.costRatios);
        text += fmt::format(
            " {}: a mediump frame takes a median **{:.2f}x** the highp frame of the same "
            "cell (range {:.2f}x to {:.2f}x over {} GPU cells).",
            ratio > 1.0 ? "On llvmpipe mediump is not the cheaper option"
                        : "On llvmpipe mediump is the cheaper option here",
            ratio, shadelab::quantile(f.costRatios, 0.0), shadelab::quantile(f.costRatios, 1.0),
            f.costRatios.size());
        if (!f.phongRatios.empty())
            text += fmt::format(
                " Where the fragment shader dominates (Phong on the sphere at {}, {}), "
                "mediump takes a median {:.2f}x highp's time.",
                sizeText(f.largest), render::toString(shownBackend(c)), median(f.phongRatios));
    }
    return text + "\n";
}

// 7. What a light costs: the lights study's median frame time against the light count (the
// least-squares slope), per mode and tessellation; what a shader for more lights than the
// scene has would cost; the first frame, which compiles the bigger shader.
//
// A cell's cost per light is "measured" only where the most-lights frame and the fewest-lights
// frame differ by more than the wider of their interquartile ranges.
struct LightSlope {
    int tessellation = 0;
    double slope = 0.0;
    double fewestMs = 0.0, mostMs = 0.0; // the fewest-lights and the most-lights frames
    double spread = 0.0;                 // the wider of their interquartile ranges
    bool aboveSpread = false;
};

struct LightCostFigures {
    const BenchScene* study = nullptr;
    int fewest = 0, most = 0;                              // light counts
    std::map<ShadingMode, std::vector<LightSlope>> slopes; // by tessellation, coarse to fine
    // of the most-lights frame to the fewest-lights frame, where measured
    double largestRatio = 0.0;
    // At the coarsest tessellation: Phong's first frames with the fewest and the most lights;
    // Gouraud's and Phong's highlights with the most.
    const BenchRow* phongFewest = nullptr;
    const BenchRow* phongMost = nullptr;
    const BenchRow* gouraudMost = nullptr;
};

// The slope of one mode at one tessellation; nullopt where fewer than two light counts were
// measured.
std::optional<LightSlope> lightSlope(const BenchResults& results, const BenchScene& study,
                                     ShadingMode mode, int tessellation) {
    std::vector<const BenchRow*> rows; // by light count, ascending
    for (int n : study.lightCounts)
        if (const BenchRow* row =
                shownRow(results, study.name, mode, tessellation, Interpolation::Perspective, n))
            rows.push_back(row);
    if (rows.size() < 2) return std::nullopt;
    std::vector<std::pair<double, double>> msByLights;
    for (const BenchRow* r : rows)
        msByLights.emplace_back(r->cell.lights, r->timing.medianMs);
    LightSlope s;
    s.tessellation = tessellation;
    s.slope = leastSquaresSlope(msByLights);
    const Timing &fewestTiming = rows.front()->timing, &mostTiming = rows.back()->timing;
    s.fewestMs = fewestTiming.medianMs;
    s.mostMs = mostTiming.medianMs;
    s.spread = std::max(fewestTiming.q3Ms - fewestTiming.q1Ms, mostTiming.q3Ms - mostTiming.q1Ms);
    s.aboveSpread = s.mostMs - s.fewestMs > s.spread && s.slope > 0.0;
    return s;
}

// Not a cost: sub-millisecond frames on llvmpipe swing by more than their quartiles show from
// one cell to the next.
bool fasterWithMoreLights(const LightSlope& s) { return s.mostMs < s.fewestMs - s.spread; }

std::optional<LightCostFigures> lightCostFigures(const BenchResults& results) {
    const BenchConfig& c = results.config;
    LightCostFigures f;
    f.study = sceneNamed(c, "lights");
    if (!f.study || f.study->lightCounts.size() < 2) return std::nullopt;
    f.fewest = f.study->lightCounts.front();
    f.most = f.study->lightCounts.back();
    for (ShadingMode mode : c.modes)
        for (int t : f.study->tessellations) {
            const std::optional<LightSlope> s = lightSlope(results, *f.study, mode, t);
            if (!s) continue;
            f.slopes[mode].push_back(*s);
            if (!fasterWithMoreLights(*s) && s->aboveSpread && s->fewestMs > 0)
                f.largestRatio = std::max(f.largestRatio, s->mostMs / s->fewestMs);
        }
    const int t = f.study->tessellations.front();
    const auto at = [&](ShadingMode mode, int lights) {
        return shownRow(results, f.study->name, mode, t, Interpolation::Perspective, lights);
    };
    f.phongFewest = at(ShadingMode::Phong, f.fewest);
    f.phongMost = at(ShadingMode::Phong, f.most);
    f.gouraudMost = at(ShadingMode::Gouraud, f.most);
    return f;
}

// One mode's line: each tessellation's cost per light, or why none is given.
std::string lightSlopesText(const std::vector<LightSlope>& slopes, int most) {
    std::string line;
    for (const LightSlope& s : slopes) {
        const int t = s.tessellation;
        const double base = s.fewestMs, last = s.mostMs;
        if (fasterWithMoreLights(s)) {
            line +=
                fmt::format("{}{} segments no cost measured (the {}-light frame was the faster: "
                            "{:.3f} ms against {:.3f} ms)",
                            line.empty() ? "" : "; ", t, most, last, base);
        } else if (s.aboveSpread) {
            line += fmt::format(
                "{}{} segments {:+.3f} ms per light on {:.3f} ms ({} lights: {:.2f}x)",
                line.empty() ? "" : "; ", t, s.slope, base, most, base > 0 ? last / base : 0.0);
        } else {
            line += fmt::format(
                "{}{} segments no cost above the spread ({:.3f} ms, {} lights {:.3f} ms, "
                "interquartile range up to {:.3f} ms)",
                line.empty() ? "" : "; ", t, base, most, last, s.spread);
        }
    }
    return line;
}

std::string lightCostText(const BenchConfig& c, const LightCostFigures& f) {
    const int fewest = f.fewest, most = f.most;
    std::string counts;
    for (int n : f.study->lightCounts)
        counts += fmt::format("{}{}", counts.empty() ? "" : ", ", n);
    std::string text = fmt::format(
        "- **What a light costs** (the sphere with {} point lights, {} {}, {}; every count is its "
        "own shader variant, NUM_LIGHTS). Milliseconds each light adds to a frame (least-squares "
        "slope of the median frame time over the light counts), on the {}-light frame:\n",
        counts, render::toString(shownBackend(c)), toString(shownPrecision(c)),
        sizeText(referenceSize(c)), fewest);
    const auto slopesOf = [&](ShadingMode mode) {
        const auto found = f.slopes.find(mode);
        return found == f.slopes.end() ? std::vector<LightSlope>{} : found->second;
    };
    for (ShadingMode mode : c.modes) {
        const std::string line = lightSlopesText(slopesOf(mode), most);
        if (!line.empty()) text += fmt::format("  - {}: {}.\n", toString(mode), line);
    }
    const auto perLight = [&](ShadingMode mode) {
        std::string list;
        for (const LightSlope& s : slopesOf(mode))
            list += fmt::format("{}{} ms at {} segments", list.empty() ? "" : ", ",
                                s.aboveSpread ? fmt::format("{:.3f}", s.slope) : std::string("~0"),
                                s.tessellation);
        return list;
    };
    const int t = f.study->tessellations.front();
    std::string notes;
    if (hasMode(c, ShadingMode::Gouraud) && hasMode(c, ShadingMode::Phong))
        notes +=
            fmt::format(" Gouraud lights each vertex, so a light costs it {}; Phong lights each "
                        "fragment, {}.",
                        perLight(ShadingMode::Gouraud), perLight(ShadingMode::Phong));
    if (hasMode(c, ShadingMode::Phong) && f.phongFewest && f.phongMost)
        notes += fmt::format(
            " A fresh renderer's first Phong frame (shader compilation included) takes {:.1f} "
            "ms with {} {} and {:.1f} ms with {} ({} segments).",
            f.phongFewest->timing.firstFrameMs, fewest, fewest == 1 ? "light" : "lights",
            f.phongMost->timing.firstFrameMs, most, t);
    if (hasMode(c, ShadingMode::Gouraud) && hasMode(c, ShadingMode::Phong) && f.gouraudMost &&
        f.phongMost)
        notes += fmt::format(
            " With {} lights ({} highlights) at {} segments, Gouraud is {:.2f} steps RMS from "
            "the exact image in the highlights and Phong {:.2f}.",
            most, most, t, f.gouraudMost->accuracy.highlightRmse,
            f.phongMost->accuracy.highlightRmse);
    if (f.largestRatio > 1.05)
        notes += fmt::format(
            " Up to {:.2f}x the frame time is what a shader written for {} lights costs a "
            "scene that has {}: why shadelab compiles one variant per light count.",
            f.largestRatio, most, fewest);
    if (!notes.empty()) text += "  -" + notes + "\n";
    return text;
}

// 8. --mode auto (docs/auto.md): every auto cell against its budget of Phong on its own
// backend; per scene at its largest size and E = 2, the speed-up over Phong, auto's frame
// against the oracle's, and what was chosen; the prediction's time on the largest mesh.
struct AutoBudgets {
    std::size_t cells = 0, within = 0;
    int largestStep = 0;
    std::vector<const BenchRow*> over; // beyond the budget or the coverage
};

// One scene at its largest size: auto's cells against Phong's and the oracle's.
struct AutoSceneFigures {
    const BenchScene* scene = nullptr;
    Size largest;
    std::vector<double> speedUps, againstOracle; // Phong's frame / auto's, auto's / the oracle's
    int allPhong = 0, slower = 0;
    std::vector<std::pair<int, const AutoFigures*>> chosen; // by tessellation
};

struct AutoFiguresOfRun {
    AutoBudgets budgets;
    render::BackendKind backend{};
    int budget = 0;
    std::vector<AutoSceneFigures> scenes; // those with a cell compared
    // The largest mesh's auto cell and its Phong cell; the prediction's time over the oracle's.
    const BenchRow* biggest = nullptr;
    const BenchRow* biggestPhong = nullptr;
    std::vector<double> oracleDecide;
};

AutoBudgets autoBudgets(const BenchResults& results) {
    AutoBudgets b;
    for (const BenchRow& row : results.rows) {
        if (!row.autoFigures) continue;
        ++b.cells;
        const AutoFigures& a = *row.autoFigures;
        const double image = static_cast<double>(row.cell.size.width) * row.cell.size.height;
        b.largestStep = std::max(b.largestStep, a.phongLargest);
        if (a.phongLargest <= row.cell.budget &&
            static_cast<double>(a.phongCoverageMismatch) <= 1e-4 * image)
            ++b.within;
        else
            b.over.push_back(&row);
    }
    return b;
}

AutoSceneFigures autoSceneFigures(const BenchResults& results, const BenchScene& scene,
                                  render::BackendKind backend, int budget) {
    AutoSceneFigures f;
    f.scene = &scene;
    for (Size s : sizesOf(scene, results.config))
        if (s.width * s.height > f.largest.width * f.largest.height) f.largest = s;
    for (int t : scene.tessellations) {
        const BenchRow* phong =
            findRow(results, scene.name, ShadingMode::Phong, t, backend, Precision::Highp,
                    f.largest, Interpolation::Perspective, shownLightCount(scene));
        const BenchRow* chosen = nullptr;
        for (const BenchRow& row : results.rows)
            if (row.autoFigures && row.cell.scene.name == scene.name &&
                row.cell.tessellation == t && row.cell.backend == backend &&
                row.cell.budget == budget && row.cell.size.width == f.largest.width &&
                row.cell.size.height == f.largest.height)
                chosen = &row;
        if (!chosen || !phong || !(chosen->timing.medianMs > 0.0)) continue;
        const AutoFigures& a = *chosen->autoFigures;
        f.speedUps.push_back(phong->timing.medianMs / chosen->timing.medianMs);
        if (a.oracleTiming.medianMs > 0.0)
            f.againstOracle.push_back(chosen->timing.medianMs / a.oracleTiming.medianMs);
        if (a.mix == "1 phong") ++f.allPhong;
        const double spread = std::max(chosen->timing.q3Ms - chosen->timing.q1Ms,
                                       phong->timing.q3Ms - phong->timing.q1Ms);
        if (a.mix != "1 phong" && chosen->timing.medianMs - phong->timing.medianMs > spread)
            ++f.slower;
        f.chosen.emplace_back(t, &a);
    }
    return f;
}

std::optional<AutoFiguresOfRun> autoFiguresOfRun(const BenchResults& results) {
    const BenchConfig& c = results.config;
    if (c.budgets.empty()) return std::nullopt;
    AutoFiguresOfRun f;
    f.budgets = autoBudgets(results);
    if (f.budgets.cells == 0) return std::nullopt;
    f.backend = shownBackend(c);
    f.budget =
        std::find(c.budgets.begin(), c.budgets.end(), 2) != c.budgets.end() ? 2 : c.budgets.front();
    for (const BenchScene& scene : c.scenes) {
        AutoSceneFigures s = autoSceneFigures(results, scene, f.backend, f.budget);
        if (!s.speedUps.empty()) f.scenes.push_back(std::move(s));
    }
    // The prediction's time where it matters most: the largest mesh, against its Phong frame.
    for (const BenchRow& row : results.rows) {
        if (!row.autoFigures || row.cell.backend != f.backend) continue;
        const BenchRow* phong = findRow(results, row.cell.scene.name, ShadingMode::Phong,
                                        row.cell.tessellation, f.backend, Precision::Highp,
                                        row.cell.size, Interpolation::Perspective, row.cell.lights);
        if (!phong) continue;
        if (!f.biggestPhong || phong->triangles > f.biggestPhong->triangles ||
            (phong->triangles == f.biggestPhong->triangles &&
             row.autoFigures->decideMs > f.biggest->autoFigures->decideMs)) {
            f.biggest = &row;
            f.biggestPhong = phong;
        }
    }
    for (const BenchRow& row : results.rows)
        if (row.autoFigures && row.autoFigures->oracleDecideMs > 0.0)
            f.oracleDecide.push_back(row.autoFigures->decideMs / row.autoFigures->oracleDecideMs);
    return f;
}

std::string autoSceneText(const AutoSceneFigures& f, render::BackendKind backend, int budget) {
    std::string mixes;
    for (const auto& [t, a] : f.chosen)
        mixes += fmt::format("{}{}: {}{}", mixes.empty() ? "" : "; ", t, a->mix,
                             a->oracleMix == a->mix ? std::string()
                                                    : fmt::format(" (oracle {})", a->oracleMix));
    const auto oracle = [&](double q) {
        return f.againstOracle.empty() ? 0.0 : shadelab::quantile(f.againstOracle, q);
    };
    return fmt::format("  - {} at {} ({}), E = {}: auto's median speed-up over Phong across "
                       "{} tessellations **{:.2f}x** "
                       "(range {:.2f}x to {:.2f}x); its frame takes a median **{:.2f}x** the "
                       "oracle's (range {:.2f}x to "
                       "{:.2f}x); {} of {} chose Phong throughout (Phong's draws); elsewhere "
                       "slower than Phong by more than "
                       "the interquartile range in {}. Chosen, by tessellation: {}.\n",
                       f.scene->name, sizeText(f.largest), render::toString(backend), budget,
                       f.speedUps.size(), median(f.speedUps), shadelab::quantile(f.speedUps, 0.0),
                       shadelab::quantile(f.speedUps, 1.0), oracle(0.5), oracle(0.0), oracle(1.0),
                       f.allPhong, f.speedUps.size(), f.slower, mixes);
}

std::string autoText(const BenchConfig& c, const AutoFiguresOfRun& f) {
    const AutoBudgets& b = f.budgets;
    std::string over;
    for (const BenchRow* row : b.over)
        over +=
            fmt::format("{}{} ({} steps, {} pixels covered in one only)", over.empty() ? "" : "; ",
                        row->cell.label(), row->autoFigures->phongLargest,
                        row->autoFigures->phongCoverageMismatch);
    std::string budgets;
    for (int e : c.budgets)
        budgets += fmt::format("{}{}", budgets.empty() ? "" : ", ", e);
    std::string text = fmt::format(
        "- **`--mode auto`** (the predicted choice drawn; budgets {} steps; {} cells). Against "
        "Phong on the "
        "same backend, **{} of {} cells are within their budget** (largest step {}{}){}.\n",
        budgets, b.cells, b.within, b.cells, b.largestStep,
        ", pixels covered in only one image at most 0.01%",
        over.empty() ? "" : fmt::format("; over: {}", over));
    for (const AutoSceneFigures& scene : f.scenes)
        text += autoSceneText(scene, f.backend, f.budget);
    if (f.biggest && f.biggestPhong->timing.medianMs > 0.0)
        text += fmt::format(
            "  - The prediction for the largest mesh ({}, {} triangles, {}) took "
            "{:.2f} ms, {:.1f}% of its Phong "
            "frame ({:.2f} ms). Over all auto cells the prediction took a median "
            "{:.3f}x the oracle's time to "
            "decide (the oracle draws and measures images).\n",
            f.biggest->cell.label(), f.biggestPhong->triangles, f.biggest->autoFigures->mix,
            f.biggest->autoFigures->decideMs,
            100.0 * f.biggest->autoFigures->decideMs / f.biggestPhong->timing.medianMs,
            f.biggestPhong->timing.medianMs, f.oracleDecide.empty() ? 0.0 : median(f.oracleDecide));
    return text;
}

// The cost model against the frames (docs/auto.md "The cost model"): per backend and mode, how
// far each cell's predicted frame is from its measured median; and the auto cells whose median
// is above Phong's third quartile in the same group (auto dearer than Phong beyond its spread).
struct PredictionErrors {
    std::vector<double> relative; // |predicted - measured| / measured, cell by cell
    double worst = -1.0;
    const BenchRow* worstRow = nullptr;
};

struct CostModelFigures {
    std::map<std::pair<std::string, std::string>, PredictionErrors> byBackendAndMode;
    std::size_t autoCells = 0; // with a Phong cell to compare
    int aboveCount = 0;
    // The first 12 auto cells above Phong's third quartile, each with its Phong cell.
    std::vector<std::pair<const BenchRow*, const BenchRow*>> above;
};

CostModelFigures costModelFigures(const BenchResults& results) {
    CostModelFigures f;
    for (const BenchRow& row : results.rows) {
        if (row.predictedMs < 0.0 || !(row.timing.medianMs > 0.0)) continue;
        PredictionErrors& e =
            f.byBackendAndMode[{render::toString(row.cell.backend), row.cell.modeName()}];
        const double relative =
            std::abs(row.predictedMs - row.timing.medianMs) / row.timing.medianMs;
        e.relative.push_back(relative);
        if (relative > e.worst) {
            e.worst = relative;
            e.worstRow = &row;
        }
    }
    for (const BenchRow& row : results.rows) {
        if (!row.autoFigures || !(row.timing.medianMs > 0.0)) continue;
        const BenchRow* phong = findRow(results, row.cell.scene.name, ShadingMode::Phong,
                                        row.cell.tessellation, row.cell.backend, Precision::Highp,
                                        row.cell.size, Interpolation::Perspective, row.cell.lights);
        if (!phong) continue;
        ++f.autoCells;
        if (row.timing.medianMs > phong->timing.q3Ms) {
            ++f.aboveCount;
            if (f.aboveCount <= 12) f.above.emplace_back(&row, phong);
        }
    }
    return f;
}

std::string costModelText(const CostModelFigures& f) {
    std::string text;
    if (!f.byBackendAndMode.empty()) {
        text += "- **The cost model** (the frame each cell's drawing is predicted to take, "
                "`predicted_ms`, against "
                "its measured median; the model auto decided with):\n";
        for (const auto& [key, e] : f.byBackendAndMode) {
            const BenchRow& worst = *e.worstRow;
            const std::string worstLabel =
                fmt::format("{}: {:.3f} ms predicted, {:.3f} measured", worst.cell.label(),
                            worst.predictedMs, worst.timing.medianMs);
            text += fmt::format(
                "  - {} {}: {} cells, median relative error **{:.1f}%**, worst {:.1f}% ({})\n",
                key.first, key.second, e.relative.size(), 100.0 * median(e.relative),
                100.0 * e.worst, worstLabel);
        }
    }
    std::string above;
    for (const auto& [row, phong] : f.above)
        above += fmt::format("{}{} ({}: {:.3f} ms, Phong's third quartile {:.3f})",
                             above.empty() ? "" : "; ", row->cell.label(), row->autoFigures->mix,
                             row->timing.medianMs, phong->timing.q3Ms);
    if (f.autoCells > 0)
        text +=
            fmt::format("- **Auto against Phong's spread**: {} of {} auto cells have a median "
                        "frame above Phong's "
                        "third quartile in the same group{}{}{}.\n",
                        f.aboveCount, f.autoCells, above.empty() ? "" : ": ", above,
                        f.aboveCount > 12 ? fmt::format(" and {} more", f.aboveCount - 12) : "");
    return text;
}

// The auto cells of the shown backend: what was predicted, what the oracle chose, the frames.
std::string autoTable(const BenchResults& results) {
    const BenchConfig& c = results.config;
    std::string text;
    for (const BenchRow& row : results.rows) {
        if (!row.autoFigures || row.cell.backend != shownBackend(c)) continue;
        const AutoFigures& a = *row.autoFigures;
        const BenchRow* phong = findRow(results, row.cell.scene.name, ShadingMode::Phong,
                                        row.cell.tessellation, row.cell.backend, Precision::Highp,
                                        row.cell.size, Interpolation::Perspective, row.cell.lights);
        text += fmt::format(
            "| {} | {} | {} | {} | {} | {} | {:.2f} | {:.3f} | {} | {:.2f} | {} | {} | {:.3f} | "
            "{:.2f} | "
            "{:.1f} |\n",
            row.cell.scene.name, row.cell.tessellation, sizeText(row.cell.size), row.cell.budget,
            a.mix, row.triangles, a.bound, row.timing.medianMs,
            phong ? fmt::format("{:.3f}", phong->timing.medianMs) : std::string("-"), a.decideMs,
            a.phongLargest, a.oracleMix, a.oracleTiming.medianMs,
            phong && row.timing.medianMs > 0.0 ? phong->timing.medianMs / row.timing.medianMs : 0.0,
            a.oracleDecideMs);
    }
    if (text.empty()) return "";
    return fmt::format("\n### auto ({} highp; the predicted choice, Phong and the oracle's choice, "
                       "each timed in the "
                       "same rounds)\n\n",
                       render::toString(shownBackend(c))) +
           "| scene | tessellation | size | E | predicted | triangles | bound | frame ms | phong "
           "ms | predict ms | "
           "step from phong | oracle | oracle ms | speed-up | oracle decide ms |\n"
           "|---|---:|---|---:|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|\n" +
           text;
}

std::string sceneTable(const BenchResults& results, const BenchScene& scene) {
    const BenchConfig& c = results.config;
    std::string text =
        fmt::format("\n### {} ({} {}, {})\n\n", scene.name, render::toString(shownBackend(c)),
                    toString(shownPrecision(c)), sizeText(referenceSize(c)));
    const bool lights = scene.lightCounts.size() > 1;
    // Merged shards: which shard measured each row (times compare within a shard only).
    const bool sharded = results.shards.size() > 1;
    text += fmt::format("| mode | tessellation | {} | triangles | frame ms median [q1, q3] | first "
                        "frame ms | RMSE | max | "
                        "p99 | highlight RMSE | silhouette % |{}\n",
                        !lights                    ? "interpolation"
                        : scene.interpolationStudy ? "interpolation, lights"
                                                   : "lights",
                        sharded ? " shard |" : "");
    text += std::string("|---|---:|---|---:|---|---:|---:|---:|---:|---:|---:|") +
            (sharded ? "---:|" : "") + "\n";
    for (const BenchRow& row : results.rows) {
        if (row.cell.scene.name != scene.name || !isShown(c, row.cell)) continue;
        const ShardRecord* shard = results.measuredBy(row);
        text += fmt::format(
            "| {} | {} | {} | {} | {:.3f} [{:.3f}, {:.3f}] | {:.1f} | {:.2f} | {:.0f} | {:.0f} | "
            "{:.2f} | {:.3f} |{}\n",
            row.cell.isAuto() ? fmt::format("auto {}", row.cell.budget) : row.cell.modeName(),
            row.cell.tessellation,
            !lights ? std::string(toString(row.cell.interpolation))
            : scene.interpolationStudy
                ? fmt::format("{}, {}", toString(row.cell.interpolation), row.cell.lights)
                : std::to_string(row.cell.lights),
            row.triangles, row.timing.medianMs, row.timing.q1Ms, row.timing.q3Ms,
            row.timing.firstFrameMs, row.accuracy.rmse, row.accuracy.maxError,
            row.accuracy.p99Error, row.accuracy.highlightRmse,
            row.accuracy.silhouetteMismatchPercent(),
            sharded && shard ? fmt::format(" {} |", shard->shard.index)
            : sharded        ? " - |"
                             : "");
    }
    return text;
}

} // namespace

const BenchRow* findRow(const BenchResults& results, const std::string& scene, ShadingMode mode,
                        int tessellation, render::BackendKind backend, Precision precision,
                        Size size, Interpolation interpolation, int lights) {
    for (const BenchRow& row : results.rows) {
        const BenchCell& c = row.cell;
        if (!c.isAuto() && c.scene.name == scene && c.mode == mode &&
            c.tessellation == tessellation && c.backend == backend && c.precision == precision &&
            c.size.width == size.width && c.size.height == size.height &&
            c.interpolation == interpolation && c.lights == lights)
            return &row;
    }
    return nullptr;
}

namespace {

// The title, and how the numbers were made: the command, the version, the machine, the matrix.
std::string reportIntroduction(const BenchResults& results, const fs::path& outDir,
                               const fs::path& reportPath, const std::string& links) {
    const BenchConfig& c = results.config;
    std::string text = "# The speed-for-accuracy trade, measured\n\n";
    text += "<!-- Generated by `shadelab bench`; do not edit: rerun it. -->\n\n";
    std::string sizes, backends;
    for (Size s : c.sizes)
        sizes += (sizes.empty() ? "" : ", ") + sizeText(s);
    for (render::BackendKind b : c.backends)
        backends += fmt::format("{}{}", backends.empty() ? "" : ", ", render::toString(b));
    // Provenance: what measured, when, with which command (bench.json's; older files lack it).
    const Provenance& p = results.provenance;
    const std::string command =
        p.commandLine.empty() ? fmt::format("build/shadelab bench{} --out {} --markdown {}",
                                            c.quick ? " --quick" : "", outDir.generic_string(),
                                            reportPath.generic_string())
                              : p.commandLine;
    const std::string by = p.version.empty()
                               ? ""
                               : fmt::format(" (shadelab {}{})", p.version,
                                             p.commit.empty() ? "" : ", git " + p.commit);
    // A merge measured nothing itself: its shards did, each on its own machine (below).
    const std::string where =
        results.shards.size() > 1
            ? fmt::format(" from {} shards", results.shards.size())
            : fmt::format(" in {:.0f} s on {}", results.totalSeconds,
                          p.machine.empty() ? machineDescription() : p.machine);
    text += fmt::format("Generated by `{}`{}{}{}. {} cells: scenes ", command, by,
                        p.date.empty() ? "" : " on " + p.date, where, results.rows.size());
    for (std::size_t i = 0; i < c.scenes.size(); ++i)
        text += fmt::format("{}{}", i ? ", " : "", c.scenes[i].name);
    text += fmt::format(
        "; backends {}; sizes {}; shininess {}. GPU cells: {} warm-up frames{}, then {} "
        "round(s) of {} timed frames (draw + glFinish; readback timed apart); cpu "
        "cells: {} frame(s) a round. Errors are against the exact image ({}x{} "
        "ray-cast samples per pixel, `--backend exact`), in 8-bit steps over the "
        "object's footprint. The whole table: [bench.csv]({}/bench.csv), "
        "[bench.json]({}/bench.json).\n\n",
        backends, sizes, c.shininess, c.warmup,
        c.switchWarmupMs > 0
            ? fmt::format(" (and {:.0f} ms of untimed frames after another backend's cells)",
                          c.switchWarmupMs)
            : "",
        c.repeats, c.frames, c.cpuFrames, c.exactSamples, c.exactSamples, links, links);
    return text;
}

// Who measured what: the shards' table and drivers, or the one run's drivers.
std::string reportMeasuredBy(const BenchResults& results) {
    const Provenance& p = results.provenance;
    std::string text;
    if (results.shards.size() > 1) {
        // Who measured what; the reading below takes no ratio between two shards' frames.
        text += fmt::format("Measured in {} shards (`bench --shard K/{}`, cut by {}), {:.0f} s of "
                            "measuring in all. "
                            "Frame times are compared only between cells one shard measured: the "
                            "cells of a group (a "
                            "scene at a tessellation, all its sizes) are always one shard's.\n\n",
                            results.shards.size(), results.shards.size(),
                            results.shards.front().split, results.totalSeconds);
        text += "| shard | machine | shadelab | date | groups | seconds "
                "|\n|---:|---|---|---|---|---:|\n";
        for (const ShardRecord& record : results.shards) {
            std::vector<std::string> groups;
            for (const BenchGroup& group : record.groups)
                groups.push_back(group.text());
            text += fmt::format(
                "| {} | {} | {}{} | {} | {} | {:.0f} |\n", record.shard.text(),
                record.provenance.machine, record.provenance.version,
                record.provenance.commit.empty() ? "" : " (git " + record.provenance.commit + ")",
                record.provenance.date, fmt::join(groups, ", "), record.totalSeconds);
        }
        text += "\n";
        for (const ShardRecord& record : results.shards)
            for (const auto& [name, description] : record.provenance.drivers)
                text += fmt::format("- shard {}, {}: {}\n", record.shard.text(), name, description);
    } else {
        for (const auto& [name, description] : p.drivers)
            text += fmt::format("- {}: {}\n", name, description);
    }
    return text;
}

std::string reportReading(const BenchResults& results) {
    const BenchConfig& c = results.config;
    std::string text;
    if (const BenchScene* sphere = sceneNamed(c, "sphere")) {
        if (hasMode(c, ShadingMode::Gouraud) && hasMode(c, ShadingMode::Phong)) {
            text += gouraudAgainstPhong(results, *sphere);
            if (const auto phong = phongCostFigures(results, *sphere))
                text += phongCostText(c, *sphere, *phong);
        }
        text += errorBySubdivisionText(*sphere, errorFalls(results, *sphere));
        if (const auto precisions = mediumpFigures(results, *sphere))
            text += mediumpText(c, *precisions);
    }
    text += flatExact(results);
    text += perspectiveDistortion(results);
    if (const auto lights = lightCostFigures(results)) text += lightCostText(c, *lights);
    if (const auto autos = autoFiguresOfRun(results)) text += autoText(c, *autos);
    text += costModelText(costModelFigures(results));
    return text;
}

std::string reportPictures(const BenchResults& results, const fs::path& outDir,
                           const std::string& links, const char* chart) {
    const BenchConfig& c = results.config;
    std::string text =
        fmt::format("![Pareto chart: frame time against error]({}/pareto.{})\n\n", links, chart);
    for (render::BackendKind backend : otherGpuBackends(results.config))
        text += fmt::format("![Pareto chart on {}]({}/{}.{})\n\n", render::toString(backend), links,
                            paretoChartName(backend), chart);
    if (results.shards.size() > 1)
        text += "The charts put each tessellation at its own shard's frame time: between "
                "tessellations measured in "
                "different shards (the tables' shard column), the distance along the time axis is "
                "not a measurement.\n\n";
    if (c.backends.size() * c.precisions.size() > 1)
        text += fmt::format("![Phong on every backend and precision]({}/backends.{})\n\n", links,
                            chart);
    if (sceneNamed(c, "plane"))
        text += fmt::format("![Perspective distortion by subdivision]({}/perspective.{})\n\n",
                            links, chart);
    if (const BenchScene* study = sceneNamed(c, "lights"); study && study->lightCounts.size() > 1)
        text += fmt::format("![Frame time by light count]({}/lights.{})\n\n", links, chart);
    // The contact sheet needs the renders: a run's, or a merge's from its shards; `--from`
    // links the one its folder already holds.
    std::error_code ec;
    if (!results.images.empty() || fs::is_regular_file(outDir / "contact-sheet.png", ec))
        text += fmt::format("![Contact sheet: renders and error heatmaps, mode by "
                            "tessellation]({}/contact-sheet.png)\n",
                            links);
    return text;
}

std::string reportTables(const BenchResults& results) {
    const BenchConfig& c = results.config;
    std::string text;
    for (const BenchScene& scene : c.scenes)
        text += sceneTable(results, scene);
    text += autoTable(results);
    return text;
}

} // namespace

std::string markdownReport(const BenchResults& results, const fs::path& outDir,
                           const fs::path& reportPath, ChartFormats formats) {
    const char* chart = formats.png ? "png" : "svg";
    const fs::path reportDir =
        reportPath.has_parent_path() ? reportPath.parent_path() : fs::path(".");
    const std::string links =
        fs::relative(fs::absolute(outDir), fs::absolute(reportDir)).generic_string();
    return reportIntroduction(results, outDir, reportPath, links) + reportMeasuredBy(results) +
           "\n## Reading\n\n" + reportReading(results) + "\n## Pictures\n\n" +
           reportPictures(results, outDir, links, chart) + "\n## Tables\n" + reportTables(results);
}

} // namespace shadelab::bench
