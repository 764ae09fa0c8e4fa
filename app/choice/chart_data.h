#pragma once
// What the fewer-triangles bound (choice/block_bound.h) needs of a procedural mesh whatever the
// view, computed once per mesh and kept: its charts (scene/grid_chart.h), how fast its normals
// turn in each cell, and how near another sheet of the mesh comes to each block.
#include <memory>
#include <vector>

#include "scene/grid_chart.h"
#include "scene/scene.h"

namespace shadelab::choice {

// What the bound needs of a mesh whatever the view, computed once per mesh (model space).
struct ChartData {
    GridCharts charts;
    std::size_t vertices = 0;
    std::vector<std::vector<double>> cellTurn; // per chart, per cell: its triangles' largest rate
    // Per block size (kSimplifiedBlockSizes), per chart, per block: how near another sheet of the
    // mesh comes (a lower bound; infinite where none is within a block's size). Empty for a
    // mesh of one chart.
    std::vector<std::vector<std::vector<double>>> otherSheet;
};

// The mesh and its chart data, for one prediction (the data is kept, the mesh is the caller's).
struct MeshCharts {
    const GridCharts& charts;
    const std::vector<vec3>& position; // model space
    const std::vector<vec3>& normal;
    const std::vector<std::vector<double>>& cellTurn;
    const std::vector<std::vector<std::vector<double>>>& otherSheet;
};

MeshCharts meshChartsOf(const ChartData& data, const Mesh& mesh);

// The whole blocks of `size` cells a side in each chart: rows and columns of them, from (0, 0).
struct Tiling {
    int rows = 0, columns = 0;
};
std::vector<Tiling> tilingOf(const GridCharts& charts, int size);

// Computed once per mesh and kept for the next prediction (the viewer predicts again as the
// camera moves): the last few meshes, by their contents.
std::shared_ptr<const ChartData> chartData(const Mesh& mesh); // none: the mesh has no chart

} // namespace shadelab::choice
