#pragma once
// What `shadelab bench` measures: a matrix of cells, scene x shading mode x tessellation x
// backend x precision x size (x interpolation on the textured plane, x light count on the
// lights study), each timed and compared with the exact image of its scene (app/exact/).
#include <string>
#include <vector>

#include "render/backend.h"
#include "scene/analytic.h"
#include "scene/scene.h"
#include "shading/frame.h"
#include "shading/settings.h"

namespace shadelab::bench {

struct Size {
    int width = 0, height = 0;
};
std::string sizeText(Size size); // "800x600"

// One scene of the matrix: a procedural shape at several tessellations, with its camera.
struct BenchScene {
    std::string name; // "sphere", "torus", "plane", "teapot", "facet" (untextured plane, distant)
    AnalyticSurface::Kind kind = AnalyticSurface::Kind::Sphere;
    std::vector<int> tessellations; // coarse to fine
    // The textured plane at a grazing angle is the lecture's perspective-distortion study:
    // its cells come with both interpolations.
    bool interpolationStudy = false;
    bool textured = true; // the plane's checker texture (off: plain white)
    // A directional light and a viewer 1000 radii away with a narrow field of view: where the
    // lecture says flat shading is exact on faceted geometry.
    bool distant = false;
    // Sizes for this scene only (empty: the config's). The full matrix measures every size on
    // the sphere and the others at the reference size, to keep the run in minutes.
    std::vector<Size> sizes;
    // How many point lights its cells are drawn with, ascending. Each count is its own shader
    // variant (NUM_LIGHTS) and its own exact image: what a light costs per vertex (Gouraud) and per
    // fragment (Phong). Every scene but "lights" has one.
    std::vector<int> lightCounts{1};
    // The mesh as a file gives it, without its builder's layout ("torus-file"): --mode auto
    // draws it with fewer triangles patch by patch, not block by block.
    bool asFile = false;
};

struct BenchConfig {
    std::vector<BenchScene> scenes;
    std::vector<ShadingMode> modes;
    std::vector<render::BackendKind> backends;
    std::vector<Precision> precisions;
    std::vector<Size> sizes;
    float shininess = 32.0f; // the lecture's
    int frames = 10;         // timed frames per cell and round (GPU)
    int cpuFrames = 1;       // the CPU reference is ~10x slower per frame
    int warmup = 3;          // untimed frames before the first round
    // Untimed frames for at least this long before a GPU cell whose predecessor ran on another
    // backend (bench_run.cpp says why).
    double switchWarmupMs = 200.0;
    int repeats = 3;      // rounds; each cell's frames are measured once per round
    int exactSamples = 4; // the exact image's N x N samples per pixel
    // `--mode auto`'s error budgets E (docs/auto.md): one auto cell per budget beside the modes,
    // at highp with perspective interpolation and the scene's first light count, on the GPU
    // backends (on cpu where the matrix has no GPU backend). Empty: no auto cells.
    std::vector<int> budgets;
    bool quick = false;
};

// The matrix: sphere, torus, plane and teapot; all modes and auto at 1, 2, 4 and 8
// steps; egl, osmesa and cpu; highp and mediump; 400x300, 800x600 and 1920x1080 (the sphere),
// 800x600 and 1920x1080 (the torus and the teapot), 800x600 (the others).
BenchConfig fullConfig();
// A small matrix for tests and a first look, under a minute on two cores.
BenchConfig quickConfig();

// The bench's names for its dimensions, as `--modes` etc. and bench.json spell them. Each
// throws Error("WHERE: unknown mode 'x' (flat, gouraud, phong)") and the like.
ShadingMode parseMode(const std::string& text, const std::string& where);
// egl, osmesa, cpu: render::parseBackendName's wording, and exact refused (the bench's reference)
render::BackendKind parseBackend(const std::string& text, const std::string& where);
Precision parsePrecision(const std::string& text, const std::string& where);
Interpolation parseInterpolation(const std::string& text, const std::string& where);
Size parseSize(const std::string& text, const std::string& where); // "WxH", each 1..8192

// The default tessellation ladder of a shape, coarse to fine.
std::vector<int> defaultTessellations(AnalyticSurface::Kind kind);
BenchScene benchScene(const std::string& name); // throws Error for an unknown name

// One cell of the matrix.
struct BenchCell {
    BenchScene scene;
    ShadingMode mode = ShadingMode::Phong;
    int tessellation = 0;
    render::BackendKind backend = render::BackendKind::Egl;
    Precision precision = Precision::Highp;
    Interpolation interpolation = Interpolation::Perspective;
    Size size;
    int lights = 1;
    // an auto cell's error budget E in 8-bit steps (mode: Phong, its reference); 0: not auto
    int budget = 0;
    bool isAuto() const { return budget > 0; }
    std::string modeName() const; // "flat", "gouraud", "phong" or "auto"
    std::string label()
        const; // "sphere:64 phong egl highp 800x600" (+ " 4 lights"), "sphere:64 auto 2 egl ..."
};

std::vector<BenchCell> expandMatrix(const BenchConfig& config);
// How many cells expandMatrix would make, counted without making them (a double: a matrix read
// from a stranger's bench.json may multiply out past any integer).
double matrixCellCount(const BenchConfig& config);
// The limits of a matrix, on the command line and in a bench.json from a stranger (whose
// matrix is expanded to check its rows): at most 256 tessellations and 64 sizes a scene, and
// 100,000 cells (the full matrix has 1,996). Throws Error naming `where`.
void checkMatrixSize(const BenchConfig& config, const std::string& where);

// A group: the cells of one scene at one tessellation (every size, backend, precision, light
// count, mode and budget). They share the uploaded scene and are timed in interleaved rounds
// on one machine, which is what lets the report compare them; so a shard of the bench
// (`bench --shard K/N`) is a set of whole groups.
struct BenchGroup {
    std::string scene;
    int tessellation = 0;
    std::string text() const; // "sphere:64"
    bool operator==(const BenchGroup&) const = default;
};
BenchGroup groupOf(const BenchCell& cell);
// The groups of a matrix in the order they are measured (scene, then tessellation).
std::vector<BenchGroup> benchGroups(const BenchConfig& config);
const std::vector<Size>& sizesOf(const BenchScene& scene, const BenchConfig& config);

// The render settings of a cell: the scene's camera, background alpha 0 (coverage), the
// config's shininess.
RenderSettings cellSettings(const BenchCell& cell, const BenchConfig& config);
// The cell's frame, resolved against `framing` (one scene per BenchScene for every
// tessellation), with the distant light of a `distant` scene and the `lights` of the cell:
// the default light turned about the view axis through the scene's centre to N evenly spaced
// places, each with 1/N of the default diffuse colour (the lit sphere as bright as with one)
// and the whole specular colour (N highlights, each as strong as the one).
Frame cellFrame(const Scene& framing, const BenchCell& cell, const BenchConfig& config);

// The scene of a cell at a tessellation (procedural, with the BenchScene's variations).
Scene benchSceneAt(const BenchScene& scene, int tessellation);
// One camera and light per scene for every tessellation and for the exact image, so errors
// compare like with like: the scene at a fine tessellation, whose bounding sphere is the
// surface's to within a few parts in 10^5.
Scene framingScene(const BenchScene& scene);

} // namespace shadelab::bench
