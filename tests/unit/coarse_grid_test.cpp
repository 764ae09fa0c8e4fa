// The same surface with fewer triangles (scene/grid_chart.h, scene/coarse_grid.h): a procedural
// mesh's cells found as its builder made them, and any mix of coarse and fine blocks drawn
// without a crack, from the mesh's own vertices.
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "scene/coarse_grid.h"
#include "scene/grid_chart.h"
#include "scene/normals.h"
#include "scene/procedural.h"
#include "support/mesh_edges.h"

namespace shadelab {
namespace {

std::size_t trianglesInCells(const GridCharts& charts) {
    std::size_t n = 0;
    for (const auto& cells : charts.cellTriangles)
        for (const auto& cell : cells)
            n += (cell[0] >= 0) + (cell[1] >= 0);
    return n;
}

TEST(GridCharts, EveryTriangleOfAProceduralMeshIsInACellOrAPoleFan) {
    struct Shape {
        Mesh mesh;
        std::size_t charts, others;
    };
    const std::vector<Shape> shapes{{procedural::torus(16, 8, 1.0f, 0.35f), 1, 0},
                                    {procedural::uvSphere(12, 8), 1, 2 * 12},
                                    {procedural::plane(5, 2.0f), 1, 0},
                                    {procedural::teapot(4), 32, 0}};
    for (const Shape& s : shapes) {
        const std::optional<GridCharts> charts = gridCharts(s.mesh);
        ASSERT_TRUE(charts) << s.mesh.name;
        EXPECT_EQ(charts->charts.size(), s.charts) << s.mesh.name;
        EXPECT_EQ(charts->otherTriangles.size(), s.others) << s.mesh.name;
        EXPECT_EQ(trianglesInCells(*charts) + charts->otherTriangles.size(), s.mesh.triangleCount())
            << s.mesh.name;
    }
    // The teapot leaves the zero-area halves out, where a patch edge collapses: those cells
    // are not whole.
    const Mesh teapot = procedural::teapot(4);
    const GridCharts charts = *gridCharts(teapot);
    std::size_t partial = 0;
    for (std::size_t k = 0; k < charts.charts.size(); ++k)
        for (int r = 0; r < charts.charts[k].rows; ++r)
            for (int c = 0; c < charts.charts[k].columns; ++c)
                partial += !charts.whole(k, r, c);
    EXPECT_EQ(partial, 8u * 4u); // 64 t^2 - 8 t triangles: 8 t halves left out
}

TEST(GridCharts, AMeshItsBuilderDidNotMakeAsItIsHasNone) {
    Mesh torus = procedural::torus(16, 8, 1.0f, 0.35f);
    EXPECT_FALSE(gridCharts(withNormals(torus, NormalSource::Face))) << "unshared vertices";
    Mesh file = torus;
    file.grid.reset();
    EXPECT_FALSE(gridCharts(file)) << "no layout: a file's mesh";
    Mesh turned = torus;
    std::swap(turned.indices[0], turned.indices[1]); // one triangle wound the other way
    EXPECT_FALSE(gridCharts(turned));
    Mesh outOfRange = torus;
    outOfRange.indices[5] = static_cast<std::uint32_t>(outOfRange.positions.size());
    EXPECT_FALSE(gridCharts(outOfRange));
}

// Edges not used twice once the seams' duplicated vertices are one (the builders compute the
// u = 1 column apart from u = 0, a rounding away: sin(2 pi) is not 0).
int cracksOf(Mesh mesh) {
    for (vec3& p : mesh.positions)
        p = glm::round(p * 1e5f) / 1e5f;
    return edgesNotUsedTwice(mesh);
}

CoarseBlocks everyBlock(const BlockGrid& blocks, char value) {
    CoarseBlocks coarse;
    for (const BlockGrid::Chart& b : blocks.charts)
        coarse.emplace_back(static_cast<std::size_t>(b.rows * b.columns), value);
    return coarse;
}

TEST(CoarseGrid, EveryBlockCoarseDrawsTheCornersAlone) {
    const Mesh torus = procedural::torus(32, 16, 1.0f, 0.35f);
    const GridCharts charts = *gridCharts(torus);
    for (int size : {2, 4}) {
        const BlockGrid blocks = blockGrid(charts, size);
        const Mesh coarse = coarseMesh(torus, charts, blocks, everyBlock(blocks, 1));
        EXPECT_EQ(coarse.triangleCount(), torus.triangleCount() / (size * size)) << size;
        EXPECT_EQ(cracksOf(coarse), 0) << size;
        EXPECT_FALSE(coarse.grid) << "no longer the builder's layout";
    }
    EXPECT_EQ(cracksOf(torus), 0) << "the mesh itself";
    // None coarse: the mesh's own triangles.
    const BlockGrid blocks = blockGrid(charts, 2);
    const Mesh same = coarseMesh(torus, charts, blocks, everyBlock(blocks, 0));
    EXPECT_EQ(same.triangleCount(), torus.triangleCount());
}

// Each vertex of the coarse mesh is one of the mesh's, bit for bit (nothing moved or made up).
bool verticesAreTheMeshs(const Mesh& coarse, const Mesh& mesh) {
    std::set<std::tuple<float, float, float, float, float, float>> given;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        given.insert({mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z,
                      mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z});
    for (std::size_t v = 0; v < coarse.positions.size(); ++v)
        if (!given.count({coarse.positions[v].x, coarse.positions[v].y, coarse.positions[v].z,
                          coarse.normals[v].x, coarse.normals[v].y, coarse.normals[v].z}))
            return false;
    return true;
}

// Any mix of coarse and fine blocks is watertight: where a coarse block meets a finer one it
// keeps the shared edge's vertices. The negative control: the same blocks drawn with their
// corners alone leave T-junctions, edges used once.
TEST(CoarseGrid, AnyMixOfCoarseAndFineBlocksHasNoCrack) {
    std::mt19937 random(7);
    for (const Mesh& mesh :
         {procedural::torus(32, 16, 1.0f, 0.35f), procedural::uvSphere(32, 18)}) {
        const GridCharts charts = *gridCharts(mesh);
        for (int size : {2, 4, 8}) {
            const BlockGrid blocks = blockGrid(charts, size);
            CoarseBlocks coarse = everyBlock(blocks, 0);
            for (auto& chart : coarse)
                for (char& b : chart)
                    b = static_cast<char>(random() % 2);
            const Mesh drawn = coarseMesh(mesh, charts, blocks, coarse);
            EXPECT_EQ(cracksOf(drawn), 0) << mesh.name << " x" << size;
            EXPECT_LT(drawn.triangleCount(), mesh.triangleCount()) << mesh.name << " x" << size;
            EXPECT_TRUE(verticesAreTheMeshs(drawn, mesh)) << mesh.name << " x" << size;

            // The control: every coarse block as its two corner triangles, fine blocks as cells.
            Mesh unstitched = mesh;
            unstitched.indices.clear();
            const GridChart& g = charts.charts[0];
            for (int r = 0; r < g.rows; ++r)
                for (int c = 0; c < g.columns; ++c) {
                    const int br = r / size, bc = c / size;
                    const bool isCoarse =
                        br < blocks.charts[0].rows && bc < blocks.charts[0].columns &&
                        coarse[0][static_cast<std::size_t>(br * blocks.charts[0].columns + bc)];
                    if (!isCoarse) {
                        for (std::int32_t t : charts.trianglesOf(0, r, c))
                            for (int i = 0; i < 3; ++i)
                                unstitched.indices.push_back(mesh.indices[3 * t + i]);
                    } else if (r % size == 0 && c % size == 0) {
                        for (const ChartTriangle& t : coarseBlockTriangles(blocks, br, bc, 0))
                            for (const auto& [row, column] : t)
                                unstitched.indices.push_back(g.vertex(row, column));
                    }
                }
            for (std::uint32_t t : charts.otherTriangles)
                for (int i = 0; i < 3; ++i)
                    unstitched.indices.push_back(mesh.indices[3 * t + i]);
            EXPECT_GT(cracksOf(unstitched), 0) << mesh.name << " x" << size;
        }
    }
}

// A block that keeps an edge is a fan from its centre over its outline, wound as the cells are.
TEST(CoarseGrid, AKeptEdgeMakesAFanWoundAsTheCells) {
    const Mesh plane = procedural::plane(4, 1.0f);
    const GridCharts charts = *gridCharts(plane);
    const BlockGrid blocks = blockGrid(charts, 4);
    for (unsigned kept = 0; kept < 16; ++kept) {
        const std::vector<ChartTriangle> tris = coarseBlockTriangles(blocks, 0, 0, kept);
        std::size_t outline = 4;
        for (unsigned bit = 1; bit < 16; bit <<= 1)
            outline += (kept & bit) ? 3 : 0;
        EXPECT_EQ(tris.size(), kept == 0 ? 2u : outline) << kept;
        for (const ChartTriangle& t : tris) {
            const int cross = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) -
                              (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
            EXPECT_GT(cross, 0) << "counter-clockwise in (row, column), as a cell";
        }
    }
}

} // namespace
} // namespace shadelab
