#include "scene/procedural.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace shadelab::procedural {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::uint32_t index32(std::size_t index) { return static_cast<std::uint32_t>(index); }

// Two triangles for the grid quad whose corners are given in texture order: a = (u0, v0),
// b = (u1, v0), c = (u0, v1), d = (u1, v1). With v growing downwards in the picture, as glTF
// has it, (a, c, b) and (b, c, d) are counter-clockwise seen from the side the texture is
// read unmirrored from, which every generator here makes the outside.
void addQuad(Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
}

void addVertex(Mesh& mesh, const vec3& positionModel, const vec3& normalModel, vec2 texcoord) {
    mesh.positions.push_back(positionModel);
    mesh.normals.push_back(normalModel);
    mesh.texcoords[0].push_back(texcoord);
}

// The Utah teapot as Martin Newell measured it (1975), in the data's own frame: Z up, the
// spout towards +X, the bottom at z = 0. The numbers are the public-domain data set that has
// circulated since (306 control points; patches index them from 0).
constexpr int kTeapotPointCount = 306;
constexpr double kTeapotPoints[kTeapotPointCount][3] = {
    /*   0 */ {1.4, 0, 2.4},
    {1.4, -0.784, 2.4},
    {0.784, -1.4, 2.4},
    /*   3 */ {0, -1.4, 2.4},
    {1.3375, 0, 2.53125},
    {1.3375, -0.749, 2.53125},
    /*   6 */ {0.749, -1.3375, 2.53125},
    {0, -1.3375, 2.53125},
    {1.4375, 0, 2.53125},
    /*   9 */ {1.4375, -0.805, 2.53125},
    {0.805, -1.4375, 2.53125},
    {0, -1.4375, 2.53125},
    /*  12 */ {1.5, 0, 2.4},
    {1.5, -0.84, 2.4},
    {0.84, -1.5, 2.4},
    /*  15 */ {0, -1.5, 2.4},
    {-0.784, -1.4, 2.4},
    {-1.4, -0.784, 2.4},
    /*  18 */ {-1.4, 0, 2.4},
    {-0.749, -1.3375, 2.53125},
    {-1.3375, -0.749, 2.53125},
    /*  21 */ {-1.3375, 0, 2.53125},
    {-0.805, -1.4375, 2.53125},
    {-1.4375, -0.805, 2.53125},
    /*  24 */ {-1.4375, 0, 2.53125},
    {-0.84, -1.5, 2.4},
    {-1.5, -0.84, 2.4},
    /*  27 */ {-1.5, 0, 2.4},
    {-1.4, 0.784, 2.4},
    {-0.784, 1.4, 2.4},
    /*  30 */ {0, 1.4, 2.4},
    {-1.3375, 0.749, 2.53125},
    {-0.749, 1.3375, 2.53125},
    /*  33 */ {0, 1.3375, 2.53125},
    {-1.4375, 0.805, 2.53125},
    {-0.805, 1.4375, 2.53125},
    /*  36 */ {0, 1.4375, 2.53125},
    {-1.5, 0.84, 2.4},
    {-0.84, 1.5, 2.4},
    /*  39 */ {0, 1.5, 2.4},
    {0.784, 1.4, 2.4},
    {1.4, 0.784, 2.4},
    /*  42 */ {0.749, 1.3375, 2.53125},
    {1.3375, 0.749, 2.53125},
    {0.805, 1.4375, 2.53125},
    /*  45 */ {1.4375, 0.805, 2.53125},
    {0.84, 1.5, 2.4},
    {1.5, 0.84, 2.4},
    /*  48 */ {1.75, 0, 1.875},
    {1.75, -0.98, 1.875},
    {0.98, -1.75, 1.875},
    /*  51 */ {0, -1.75, 1.875},
    {2, 0, 1.35},
    {2, -1.12, 1.35},
    /*  54 */ {1.12, -2, 1.35},
    {0, -2, 1.35},
    {2, 0, 0.9},
    /*  57 */ {2, -1.12, 0.9},
    {1.12, -2, 0.9},
    {0, -2, 0.9},
    /*  60 */ {-0.98, -1.75, 1.875},
    {-1.75, -0.98, 1.875},
    {-1.75, 0, 1.875},
    /*  63 */ {-1.12, -2, 1.35},
    {-2, -1.12, 1.35},
    {-2, 0, 1.35},
    /*  66 */ {-1.12, -2, 0.9},
    {-2, -1.12, 0.9},
    {-2, 0, 0.9},
    /*  69 */ {-1.75, 0.98, 1.875},
    {-0.98, 1.75, 1.875},
    {0, 1.75, 1.875},
    /*  72 */ {-2, 1.12, 1.35},
    {-1.12, 2, 1.35},
    {0, 2, 1.35},
    /*  75 */ {-2, 1.12, 0.9},
    {-1.12, 2, 0.9},
    {0, 2, 0.9},
    /*  78 */ {0.98, 1.75, 1.875},
    {1.75, 0.98, 1.875},
    {1.12, 2, 1.35},
    /*  81 */ {2, 1.12, 1.35},
    {1.12, 2, 0.9},
    {2, 1.12, 0.9},
    /*  84 */ {2, 0, 0.45},
    {2, -1.12, 0.45},
    {1.12, -2, 0.45},
    /*  87 */ {0, -2, 0.45},
    {1.5, 0, 0.225},
    {1.5, -0.84, 0.225},
    /*  90 */ {0.84, -1.5, 0.225},
    {0, -1.5, 0.225},
    {1.5, 0, 0.15},
    /*  93 */ {1.5, -0.84, 0.15},
    {0.84, -1.5, 0.15},
    {0, -1.5, 0.15},
    /*  96 */ {-1.12, -2, 0.45},
    {-2, -1.12, 0.45},
    {-2, 0, 0.45},
    /*  99 */ {-0.84, -1.5, 0.225},
    {-1.5, -0.84, 0.225},
    {-1.5, 0, 0.225},
    /* 102 */ {-0.84, -1.5, 0.15},
    {-1.5, -0.84, 0.15},
    {-1.5, 0, 0.15},
    /* 105 */ {-2, 1.12, 0.45},
    {-1.12, 2, 0.45},
    {0, 2, 0.45},
    /* 108 */ {-1.5, 0.84, 0.225},
    {-0.84, 1.5, 0.225},
    {0, 1.5, 0.225},
    /* 111 */ {-1.5, 0.84, 0.15},
    {-0.84, 1.5, 0.15},
    {0, 1.5, 0.15},
    /* 114 */ {1.12, 2, 0.45},
    {2, 1.12, 0.45},
    {0.84, 1.5, 0.225},
    /* 117 */ {1.5, 0.84, 0.225},
    {0.84, 1.5, 0.15},
    {1.5, 0.84, 0.15},
    /* 120 */ {-1.6, 0, 2.025},
    {-1.6, -0.3, 2.025},
    {-1.5, -0.3, 2.25},
    /* 123 */ {-1.5, 0, 2.25},
    {-2.3, 0, 2.025},
    {-2.3, -0.3, 2.025},
    /* 126 */ {-2.5, -0.3, 2.25},
    {-2.5, 0, 2.25},
    {-2.7, 0, 2.025},
    /* 129 */ {-2.7, -0.3, 2.025},
    {-3, -0.3, 2.25},
    {-3, 0, 2.25},
    /* 132 */ {-2.7, 0, 1.8},
    {-2.7, -0.3, 1.8},
    {-3, -0.3, 1.8},
    /* 135 */ {-3, 0, 1.8},
    {-1.5, 0.3, 2.25},
    {-1.6, 0.3, 2.025},
    /* 138 */ {-2.5, 0.3, 2.25},
    {-2.3, 0.3, 2.025},
    {-3, 0.3, 2.25},
    /* 141 */ {-2.7, 0.3, 2.025},
    {-3, 0.3, 1.8},
    {-2.7, 0.3, 1.8},
    /* 144 */ {-2.7, 0, 1.575},
    {-2.7, -0.3, 1.575},
    {-3, -0.3, 1.35},
    /* 147 */ {-3, 0, 1.35},
    {-2.5, 0, 1.125},
    {-2.5, -0.3, 1.125},
    /* 150 */ {-2.65, -0.3, 0.9375},
    {-2.65, 0, 0.9375},
    {-2, -0.3, 0.9},
    /* 153 */ {-1.9, -0.3, 0.6},
    {-1.9, 0, 0.6},
    {-3, 0.3, 1.35},
    /* 156 */ {-2.7, 0.3, 1.575},
    {-2.65, 0.3, 0.9375},
    {-2.5, 0.3, 1.125},
    /* 159 */ {-1.9, 0.3, 0.6},
    {-2, 0.3, 0.9},
    {1.7, 0, 1.425},
    /* 162 */ {1.7, -0.66, 1.425},
    {1.7, -0.66, 0.6},
    {1.7, 0, 0.6},
    /* 165 */ {2.6, 0, 1.425},
    {2.6, -0.66, 1.425},
    {3.1, -0.66, 0.825},
    /* 168 */ {3.1, 0, 0.825},
    {2.3, 0, 2.1},
    {2.3, -0.25, 2.1},
    /* 171 */ {2.4, -0.25, 2.025},
    {2.4, 0, 2.025},
    {2.7, 0, 2.4},
    /* 174 */ {2.7, -0.25, 2.4},
    {3.3, -0.25, 2.4},
    {3.3, 0, 2.4},
    /* 177 */ {1.7, 0.66, 0.6},
    {1.7, 0.66, 1.425},
    {3.1, 0.66, 0.825},
    /* 180 */ {2.6, 0.66, 1.425},
    {2.4, 0.25, 2.025},
    {2.3, 0.25, 2.1},
    /* 183 */ {3.3, 0.25, 2.4},
    {2.7, 0.25, 2.4},
    {2.8, 0, 2.475},
    /* 186 */ {2.8, -0.25, 2.475},
    {3.525, -0.25, 2.49375},
    {3.525, 0, 2.49375},
    /* 189 */ {2.9, 0, 2.475},
    {2.9, -0.15, 2.475},
    {3.45, -0.15, 2.5125},
    /* 192 */ {3.45, 0, 2.5125},
    {2.8, 0, 2.4},
    {2.8, -0.15, 2.4},
    /* 195 */ {3.2, -0.15, 2.4},
    {3.2, 0, 2.4},
    {3.525, 0.25, 2.49375},
    /* 198 */ {2.8, 0.25, 2.475},
    {3.45, 0.15, 2.5125},
    {2.9, 0.15, 2.475},
    /* 201 */ {3.2, 0.15, 2.4},
    {2.8, 0.15, 2.4},
    {0, 0, 3.15},
    /* 204 */ {0, -0.002, 3.15},
    {0.002, 0, 3.15},
    {0.8, 0, 3.15},
    /* 207 */ {0.8, -0.45, 3.15},
    {0.45, -0.8, 3.15},
    {0, -0.8, 3.15},
    /* 210 */ {0, 0, 2.85},
    {0.2, 0, 2.7},
    {0.2, -0.112, 2.7},
    /* 213 */ {0.112, -0.2, 2.7},
    {0, -0.2, 2.7},
    {-0.002, 0, 3.15},
    /* 216 */ {-0.45, -0.8, 3.15},
    {-0.8, -0.45, 3.15},
    {-0.8, 0, 3.15},
    /* 219 */ {-0.112, -0.2, 2.7},
    {-0.2, -0.112, 2.7},
    {-0.2, 0, 2.7},
    /* 222 */ {0, 0.002, 3.15},
    {-0.8, 0.45, 3.15},
    {-0.45, 0.8, 3.15},
    /* 225 */ {0, 0.8, 3.15},
    {-0.2, 0.112, 2.7},
    {-0.112, 0.2, 2.7},
    /* 228 */ {0, 0.2, 2.7},
    {0.45, 0.8, 3.15},
    {0.8, 0.45, 3.15},
    /* 231 */ {0.112, 0.2, 2.7},
    {0.2, 0.112, 2.7},
    {0.4, 0, 2.55},
    /* 234 */ {0.4, -0.224, 2.55},
    {0.224, -0.4, 2.55},
    {0, -0.4, 2.55},
    /* 237 */ {1.3, 0, 2.55},
    {1.3, -0.728, 2.55},
    {0.728, -1.3, 2.55},
    /* 240 */ {0, -1.3, 2.55},
    {1.3, 0, 2.4},
    {1.3, -0.728, 2.4},
    /* 243 */ {0.728, -1.3, 2.4},
    {0, -1.3, 2.4},
    {-0.224, -0.4, 2.55},
    /* 246 */ {-0.4, -0.224, 2.55},
    {-0.4, 0, 2.55},
    {-0.728, -1.3, 2.55},
    /* 249 */ {-1.3, -0.728, 2.55},
    {-1.3, 0, 2.55},
    {-0.728, -1.3, 2.4},
    /* 252 */ {-1.3, -0.728, 2.4},
    {-1.3, 0, 2.4},
    {-0.4, 0.224, 2.55},
    /* 255 */ {-0.224, 0.4, 2.55},
    {0, 0.4, 2.55},
    {-1.3, 0.728, 2.55},
    /* 258 */ {-0.728, 1.3, 2.55},
    {0, 1.3, 2.55},
    {-1.3, 0.728, 2.4},
    /* 261 */ {-0.728, 1.3, 2.4},
    {0, 1.3, 2.4},
    {0.224, 0.4, 2.55},
    /* 264 */ {0.4, 0.224, 2.55},
    {0.728, 1.3, 2.55},
    {1.3, 0.728, 2.55},
    /* 267 */ {0.728, 1.3, 2.4},
    {1.3, 0.728, 2.4},
    {0, 0, 0},
    /* 270 */ {1.5, 0, 0.15},
    {1.5, 0.84, 0.15},
    {0.84, 1.5, 0.15},
    /* 273 */ {0, 1.5, 0.15},
    {1.5, 0, 0.075},
    {1.5, 0.84, 0.075},
    /* 276 */ {0.84, 1.5, 0.075},
    {0, 1.5, 0.075},
    {1.425, 0, 0},
    /* 279 */ {1.425, 0.798, 0},
    {0.798, 1.425, 0},
    {0, 1.425, 0},
    /* 282 */ {-0.84, 1.5, 0.15},
    {-1.5, 0.84, 0.15},
    {-1.5, 0, 0.15},
    /* 285 */ {-0.84, 1.5, 0.075},
    {-1.5, 0.84, 0.075},
    {-1.5, 0, 0.075},
    /* 288 */ {-0.798, 1.425, 0},
    {-1.425, 0.798, 0},
    {-1.425, 0, 0},
    /* 291 */ {-1.5, -0.84, 0.15},
    {-0.84, -1.5, 0.15},
    {0, -1.5, 0.15},
    /* 294 */ {-1.5, -0.84, 0.075},
    {-0.84, -1.5, 0.075},
    {0, -1.5, 0.075},
    /* 297 */ {-1.425, -0.798, 0},
    {-0.798, -1.425, 0},
    {0, -1.425, 0},
    /* 300 */ {0.84, -1.5, 0.15},
    {1.5, -0.84, 0.15},
    {0.84, -1.5, 0.075},
    /* 303 */ {1.5, -0.84, 0.075},
    {0.798, -1.425, 0},
    {1.425, -0.798, 0},
};

// Each patch is 4 x 4 control points, row by row: the column index runs along u, the row
// index along v.
constexpr int kTeapotPatchCount = 32;
constexpr std::uint16_t kTeapotPatches[kTeapotPatchCount][16] = {
    // Rim
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
    {3, 16, 17, 18, 7, 19, 20, 21, 11, 22, 23, 24, 15, 25, 26, 27},
    {18, 28, 29, 30, 21, 31, 32, 33, 24, 34, 35, 36, 27, 37, 38, 39},
    {30, 40, 41, 0, 33, 42, 43, 4, 36, 44, 45, 8, 39, 46, 47, 12},
    // Upper body
    {12, 13, 14, 15, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59},
    {15, 25, 26, 27, 51, 60, 61, 62, 55, 63, 64, 65, 59, 66, 67, 68},
    {27, 37, 38, 39, 62, 69, 70, 71, 65, 72, 73, 74, 68, 75, 76, 77},
    {39, 46, 47, 12, 71, 78, 79, 48, 74, 80, 81, 52, 77, 82, 83, 56},
    // Lower body
    {56, 57, 58, 59, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95},
    {59, 66, 67, 68, 87, 96, 97, 98, 91, 99, 100, 101, 95, 102, 103, 104},
    {68, 75, 76, 77, 98, 105, 106, 107, 101, 108, 109, 110, 104, 111, 112, 113},
    {77, 82, 83, 56, 107, 114, 115, 84, 110, 116, 117, 88, 113, 118, 119, 92},
    // Handle
    {120, 121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135},
    {123, 136, 137, 120, 127, 138, 139, 124, 131, 140, 141, 128, 135, 142, 143, 132},
    {132, 133, 134, 135, 144, 145, 146, 147, 148, 149, 150, 151, 68, 152, 153, 154},
    {135, 142, 143, 132, 147, 155, 156, 144, 151, 157, 158, 148, 154, 159, 160, 68},
    // Spout
    {161, 162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176},
    {164, 177, 178, 161, 168, 179, 180, 165, 172, 181, 182, 169, 176, 183, 184, 173},
    {173, 174, 175, 176, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196},
    {176, 183, 184, 173, 188, 197, 198, 185, 192, 199, 200, 189, 196, 201, 202, 193},
    // Lid knob (row 0 collapses to the top centre)
    {203, 203, 203, 203, 206, 207, 208, 209, 210, 210, 210, 210, 211, 212, 213, 214},
    {203, 203, 203, 203, 209, 216, 217, 218, 210, 210, 210, 210, 214, 219, 220, 221},
    {203, 203, 203, 203, 218, 223, 224, 225, 210, 210, 210, 210, 221, 226, 227, 228},
    {203, 203, 203, 203, 225, 229, 230, 206, 210, 210, 210, 210, 228, 231, 232, 211},
    // Lid
    {211, 212, 213, 214, 233, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244},
    {214, 219, 220, 221, 236, 245, 246, 247, 240, 248, 249, 250, 244, 251, 252, 253},
    {221, 226, 227, 228, 247, 254, 255, 256, 250, 257, 258, 259, 253, 260, 261, 262},
    {228, 231, 232, 211, 256, 263, 264, 233, 259, 265, 266, 237, 262, 267, 268, 241},
    // Bottom (row 0 collapses to the centre)
    {269, 269, 269, 269, 278, 279, 280, 281, 274, 275, 276, 277, 270, 271, 272, 273},
    {269, 269, 269, 269, 281, 288, 289, 290, 277, 285, 286, 287, 273, 282, 283, 284},
    {269, 269, 269, 269, 290, 297, 298, 299, 287, 294, 295, 296, 284, 291, 292, 293},
    {269, 269, 269, 269, 299, 304, 305, 278, 296, 302, 303, 274, 293, 300, 301, 270},
};

// Cubic Bernstein polynomials and their derivatives at t.
struct CubicBasis {
    std::array<double, 4> value, derivative;
};

CubicBasis cubicBasis(double t) {
    const double s = 1.0 - t;
    return {{s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t},
            {-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t, 3.0 * t * t}};
}

struct PatchSample {
    dvec3 position, dPdu, dPdv;
};

// P(u, v) = sum over rows i and columns j of B_i(u) B_j(v) control[4 i + j].
PatchSample evaluatePatch(const std::array<dvec3, 16>& control, double u, double v) {
    const CubicBasis bu = cubicBasis(u);
    const CubicBasis bv = cubicBasis(v);
    PatchSample sample{dvec3(0.0), dvec3(0.0), dvec3(0.0)};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const dvec3& point = control[static_cast<std::size_t>(4 * i + j)];
            sample.position += bu.value[i] * bv.value[j] * point;
            sample.dPdu += bu.derivative[i] * bv.value[j] * point;
            sample.dPdv += bu.value[i] * bv.derivative[j] * point;
        }
    return sample;
}

// The data's patches all share one orientation: u steps from one row of control points to the
// next and v runs along each row (on the body: u from the rim down, v clockwise seen from
// above), so dP/du x dP/dv points inwards everywhere and the outward normal is dP/dv x dP/du.
// That also makes (u, v) a picture's (right, down) seen from outside, as on the other meshes.
// Where the cross product vanishes (a patch edge collapsed to a point) the surface still has
// a tangent plane in the limit: take it from a point a little way towards the patch centre.
dvec3 patchNormal(const std::array<dvec3, 16>& control, double u, double v) {
    for (double step : {0.0, 1e-4, 1e-3, 1e-2, 1e-1}) {
        const PatchSample sample =
            evaluatePatch(control, u + step * (0.5 - u), v + step * (0.5 - v));
        const dvec3 normal = glm::cross(sample.dPdv, sample.dPdu);
        const double scale =
            glm::dot(sample.dPdu, sample.dPdu) + glm::dot(sample.dPdv, sample.dPdv);
        if (glm::length(normal) > 1e-9 * scale) return glm::normalize(normal);
    }
    assert(false && "teapot patch without a tangent plane near the patch centre");
    return dvec3(0.0, 1.0, 0.0);
}

bool isZeroArea(const dvec3& a, const dvec3& b, const dvec3& c) {
    const double longestSquared =
        std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
    return glm::length(glm::cross(b - a, c - a)) <= 1e-10 * longestSquared;
}

} // namespace

Mesh uvSphere(int segments, int rings, float radius) {
    assert(segments >= 3 && rings >= 2 && radius > 0.0f);
    Mesh mesh;
    mesh.name = "uvSphere";
    mesh.surface = AnalyticSurface{AnalyticSurface::Kind::Sphere, radius};
    mesh.grid = GridLayout{AnalyticSurface::Kind::Sphere, segments, rings};

    // Longitude phi = 2 pi u turns from +Z towards +X, so u grows to the right seen from
    // outside; colatitude theta = pi v runs from +Y down.
    const auto pointAt = [](double u, double v) {
        const double phi = kTwoPi * u;
        const double theta = std::numbers::pi * v;
        return dvec3(std::sin(theta) * std::sin(phi), std::cos(theta),
                     std::sin(theta) * std::cos(phi));
    };

    // North pole: one vertex per slice, u at the slice's middle, so each pole triangle has
    // its own texture coordinate instead of squeezing a whole row onto one point.
    for (int j = 0; j < segments; ++j)
        addVertex(mesh, vec3(0.0f, radius, 0.0f), vec3(0.0f, 1.0f, 0.0f),
                  vec2((static_cast<float>(j) + 0.5f) / static_cast<float>(segments), 0.0f));
    // Inner latitude lines 1 .. rings - 1, segments + 1 vertices each (the seam twice).
    const std::size_t firstRingVertex = mesh.positions.size();
    for (int i = 1; i < rings; ++i) {
        const double v = static_cast<double>(i) / rings;
        for (int j = 0; j <= segments; ++j) {
            const double u = static_cast<double>(j) / segments;
            const dvec3 normal = pointAt(u, v);
            addVertex(mesh, vec3(normal * static_cast<double>(radius)), vec3(normal),
                      vec2(static_cast<float>(u), static_cast<float>(v)));
        }
    }
    const std::size_t southPoleVertex = mesh.positions.size();
    for (int j = 0; j < segments; ++j)
        addVertex(mesh, vec3(0.0f, -radius, 0.0f), vec3(0.0f, -1.0f, 0.0f),
                  vec2((static_cast<float>(j) + 0.5f) / static_cast<float>(segments), 1.0f));

    const auto ringVertex = [&](int i, int j) {
        return index32(firstRingVertex + static_cast<std::size_t>((i - 1) * (segments + 1) + j));
    };
    for (int j = 0; j < segments; ++j) {
        // The quads touching a pole lose their zero-area half.
        const std::uint32_t northPole = index32(static_cast<std::size_t>(j));
        mesh.indices.insert(mesh.indices.end(),
                            {northPole, ringVertex(1, j), ringVertex(1, j + 1)});
        for (int i = 1; i + 1 < rings; ++i)
            addQuad(mesh, ringVertex(i, j), ringVertex(i, j + 1), ringVertex(i + 1, j),
                    ringVertex(i + 1, j + 1));
        const std::uint32_t southPole = index32(southPoleVertex + static_cast<std::size_t>(j));
        mesh.indices.insert(mesh.indices.end(),
                            {ringVertex(rings - 1, j), southPole, ringVertex(rings - 1, j + 1)});
    }
    return mesh;
}

Mesh cube(float halfExtent) {
    assert(halfExtent > 0.0f);
    Mesh mesh;
    mesh.name = "cube";

    // Per face: the outward normal and the directions of +u (right) and +v (down) as seen
    // from outside, so that down x right = normal.
    struct Face {
        vec3 normal, right, down;
    };
    constexpr std::array<Face, 6> faces{{
        {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},
        {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},
        {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
    }};
    for (const Face& face : faces) {
        const std::uint32_t first = index32(mesh.positions.size());
        for (int corner = 0; corner < 4; ++corner) {
            const float u = static_cast<float>(corner % 2);
            const float v = static_cast<float>(corner / 2);
            const vec3 positionModel = halfExtent * (face.normal + (2.0f * u - 1.0f) * face.right +
                                                     (2.0f * v - 1.0f) * face.down);
            addVertex(mesh, positionModel, face.normal, vec2(u, v));
        }
        addQuad(mesh, first, first + 1, first + 2, first + 3);
    }
    return mesh;
}

Mesh torus(int majorSegments, int minorSegments, float majorRadius, float minorRadius) {
    assert(majorSegments >= 3 && minorSegments >= 3);
    assert(minorRadius > 0.0f && minorRadius < majorRadius);
    Mesh mesh;
    mesh.name = "torus";
    mesh.surface = AnalyticSurface{.kind = AnalyticSurface::Kind::Torus,
                                   .majorRadius = majorRadius,
                                   .minorRadius = minorRadius};
    mesh.grid = GridLayout{AnalyticSurface::Kind::Torus, majorSegments, minorSegments};

    // u turns around Y as on the sphere (from +Z towards +X); v = 0 is the outer equator and
    // v grows downwards there, so the texture reads unmirrored from outside.
    for (int i = 0; i <= minorSegments; ++i) {
        const double v = static_cast<double>(i) / minorSegments;
        const double theta = kTwoPi * v;
        for (int j = 0; j <= majorSegments; ++j) {
            const double u = static_cast<double>(j) / majorSegments;
            const double phi = kTwoPi * u;
            const dvec3 radial(std::sin(phi), 0.0, std::cos(phi));
            const dvec3 normal = std::cos(theta) * radial - std::sin(theta) * dvec3(0, 1, 0);
            const dvec3 position = static_cast<double>(majorRadius) * radial +
                                   static_cast<double>(minorRadius) * normal;
            addVertex(mesh, vec3(position), vec3(normal),
                      vec2(static_cast<float>(u), static_cast<float>(v)));
        }
    }
    const auto vertex = [&](int i, int j) {
        return index32(static_cast<std::size_t>(i * (majorSegments + 1) + j));
    };
    for (int i = 0; i < minorSegments; ++i)
        for (int j = 0; j < majorSegments; ++j)
            addQuad(mesh, vertex(i, j), vertex(i, j + 1), vertex(i + 1, j), vertex(i + 1, j + 1));
    return mesh;
}

Mesh plane(int subdivisions, float halfExtent) {
    assert(subdivisions >= 1 && halfExtent > 0.0f);
    Mesh mesh;
    mesh.name = "plane";
    mesh.surface = AnalyticSurface{.kind = AnalyticSurface::Kind::Plane, .halfExtent = halfExtent};
    mesh.grid = GridLayout{AnalyticSurface::Kind::Plane, subdivisions, subdivisions};

    // Seen from above, +X is right and +Z is down: the picture's orientation for u and v.
    for (int i = 0; i <= subdivisions; ++i) {
        const float v = static_cast<float>(i) / static_cast<float>(subdivisions);
        for (int j = 0; j <= subdivisions; ++j) {
            const float u = static_cast<float>(j) / static_cast<float>(subdivisions);
            const vec3 positionModel((2.0f * u - 1.0f) * halfExtent, 0.0f,
                                     (2.0f * v - 1.0f) * halfExtent);
            addVertex(mesh, positionModel, vec3(0.0f, 1.0f, 0.0f), vec2(u, v));
        }
    }
    const auto vertex = [&](int i, int j) {
        return index32(static_cast<std::size_t>(i * (subdivisions + 1) + j));
    };
    for (int i = 0; i < subdivisions; ++i)
        for (int j = 0; j < subdivisions; ++j)
            addQuad(mesh, vertex(i, j), vertex(i, j + 1), vertex(i + 1, j), vertex(i + 1, j + 1));
    return mesh;
}

Mesh teapot(int tessellation) {
    assert(tessellation >= 2);
    Mesh mesh;
    mesh.name = "teapot";
    mesh.surface = AnalyticSurface{.kind = AnalyticSurface::Kind::Teapot};
    mesh.grid = GridLayout{AnalyticSurface::Kind::Teapot, tessellation, tessellation};

    // The data's Z up becomes Y up by a quarter turn about X, (x, y, z) -> (x, z, -y): a
    // rotation, so it keeps every patch's orientation.
    const auto yUp = [](const double* zUp) { return dvec3(zUp[0], zUp[2], -zUp[1]); };

    const int side = tessellation + 1;
    std::vector<dvec3> patchPositions(static_cast<std::size_t>(side * side));
    for (const auto& patch : kTeapotPatches) {
        std::array<dvec3, 16> control;
        for (std::size_t k = 0; k < 16; ++k)
            control[k] = yUp(kTeapotPoints[patch[k]]);

        const std::uint32_t first = index32(mesh.positions.size());
        for (int i = 0; i < side; ++i) {
            const double u = static_cast<double>(i) / tessellation;
            for (int j = 0; j < side; ++j) {
                const double v = static_cast<double>(j) / tessellation;
                const dvec3 position = evaluatePatch(control, u, v).position;
                patchPositions[static_cast<std::size_t>(i * side + j)] = position;
                addVertex(mesh, vec3(position), vec3(patchNormal(control, u, v)),
                          vec2(static_cast<float>(u), static_cast<float>(v)));
            }
        }
        // u is the picture's right and v its down, as addQuad expects; drop the halves of
        // quads that touch a collapsed edge.
        const auto emit = [&](int a, int b, int c) {
            if (isZeroArea(patchPositions[static_cast<std::size_t>(a)],
                           patchPositions[static_cast<std::size_t>(b)],
                           patchPositions[static_cast<std::size_t>(c)]))
                return;
            mesh.indices.insert(mesh.indices.end(), {first + index32(static_cast<std::size_t>(a)),
                                                     first + index32(static_cast<std::size_t>(b)),
                                                     first + index32(static_cast<std::size_t>(c))});
        };
        for (int i = 0; i < tessellation; ++i)
            for (int j = 0; j < tessellation; ++j) {
                const int a = i * side + j;           // (u0, v0)
                const int b = (i + 1) * side + j;     // (u1, v0)
                const int c = i * side + j + 1;       // (u0, v1)
                const int d = (i + 1) * side + j + 1; // (u1, v1)
                emit(a, c, b);
                emit(b, c, d);
            }
    }
    return mesh;
}

int teapotPatchCount() { return kTeapotPatchCount; }

std::array<dvec3, 16> teapotPatch(int index) {
    assert(index >= 0 && index < kTeapotPatchCount);
    // teapot()'s quarter turn from the data's Z up to Y up.
    std::array<dvec3, 16> control;
    for (std::size_t k = 0; k < 16; ++k) {
        const double* zUp = kTeapotPoints[kTeapotPatches[index][k]];
        control[k] = dvec3(zUp[0], zUp[2], -zUp[1]);
    }
    return control;
}

BezierPatchPoint evaluateBezierPatch(const std::array<dvec3, 16>& control, double u, double v) {
    const PatchSample sample = evaluatePatch(control, u, v);
    return {sample.position, sample.dPdu, sample.dPdv};
}

dvec3 bezierPatchNormal(const std::array<dvec3, 16>& control, double u, double v) {
    return patchNormal(control, u, v);
}

Image checkerboard() {
    constexpr int size = 256, squares = 8, squareSize = size / squares;
    constexpr Rgba8 light{235, 230, 215, 255}, dark{40, 80, 150, 255};
    Image image(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            image.set(x, y, (x / squareSize + y / squareSize) % 2 == 0 ? light : dark);
    return image;
}

} // namespace shadelab::procedural
