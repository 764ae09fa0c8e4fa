#pragma once
// A procedural mesh seen as what its builder made it (scene/procedural.h): charts of vertices in
// rows and columns, each cell of a chart a quad of two triangles split along the same diagonal,
// so that a block of cells can be drawn as two triangles of the same surface
// (scene/coarse_grid.h) and the two drawings compared point by point in the chart's
// coordinates (choice/simplified_bound.h; docs/auto.md "Fewer triangles").
//
// The cell (r, c) is the triangles (r, c) (r + 1, c) (r, c + 1) and (r, c + 1) (r + 1, c)
// (r + 1, c + 1): counter-clockwise seen from outside, the builders' order.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "scene/scene.h"

namespace shadelab {

struct GridChart {
    int rows = 0, columns = 0; // cells; vertices are (rows + 1) x (columns + 1)
    bool wrapsRows = false;    // the last row of vertices lies on the first (torus)
    bool wrapsColumns = false; // the last column lies on the first (the u seam)
    std::uint32_t first = 0;   // vertex (r, c) = first + r * rowStride + c * columnStride
    std::uint32_t rowStride = 0, columnStride = 0;

    std::uint32_t vertex(int r, int c) const {
        return first + static_cast<std::uint32_t>(r) * rowStride +
               static_cast<std::uint32_t>(c) * columnStride;
    }
    // The index (r * columns + c) of cell (r, c), or of the cell a wrapping chart puts there;
    // none past a border that does not wrap.
    std::optional<std::size_t> cell(int r, int c) const {
        if (r < 0 || r >= rows) {
            if (!wrapsRows) return std::nullopt;
            r = (r % rows + rows) % rows;
        }
        if (c < 0 || c >= columns) {
            if (!wrapsColumns) return std::nullopt;
            c = (c % columns + columns) % columns;
        }
        return static_cast<std::size_t>(r * columns + c);
    }
};

struct GridCharts {
    std::vector<GridChart> charts;
    // Per chart, per cell (r * columns + c): the mesh's triangles in that cell, in the mesh's
    // order (two, or -1 where the builder left a zero-area half out, as the teapot's).
    std::vector<std::vector<std::array<std::int32_t, 2>>> cellTriangles;
    // Whether every triangle of cell (r, c) is there (none left out).
    bool whole(std::size_t chart, int r, int c) const {
        const auto& t = trianglesOf(chart, r, c);
        return t[0] >= 0 && t[1] >= 0;
    }
    // The mesh's triangles in no cell (the sphere's pole fans), always drawn as they are.
    std::vector<std::uint32_t> otherTriangles;

    const std::array<std::int32_t, 2>& trianglesOf(std::size_t chart, int r, int c) const {
        return cellTriangles[chart][static_cast<std::size_t>(r * charts[chart].columns + c)];
    }
};

// The charts of `mesh`, or none where it has no GridLayout or its counts do not match the
// layout's (a mesh its builder did not make as it is, e.g. unshared for face normals).
std::optional<GridCharts> gridCharts(const Mesh& mesh);

} // namespace shadelab
