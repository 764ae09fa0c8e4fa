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

// Every aligned block of `size` in every chart coarse.
CoarseBlocks everyBlock(const GridCharts& charts, int size) {
    CoarseBlocks coarse = noCoarseBlocks(charts);
    for (std::size_t k = 0; k < charts.charts.size(); ++k) {
        const GridChart& g = charts.charts[k];
        for (int r = 0; r + size <= g.rows; r += size)
            for (int c = 0; c + size <= g.columns; c += size)
                coarse[k][static_cast<std::size_t>(r * g.columns + c)] =
                    static_cast<std::uint8_t>(size);
    }
    return coarse;
}

TEST(CoarseGrid, EveryBlockCoarseDrawsTheCornersAlone) {
    // (a tube of fewer than 3 blocks around would be flat: its two sides on the same edges)
    const Mesh torus = procedural::torus(64, 32, 1.0f, 0.35f);
    const GridCharts charts = *gridCharts(torus);
    for (int size : {2, 4, 8}) {
        const Mesh coarse = coarseMesh(torus, charts, everyBlock(charts, size));
        EXPECT_EQ(coarse.triangleCount(), torus.triangleCount() / (size * size)) << size;
        EXPECT_EQ(cracksOf(coarse), 0) << size;
        EXPECT_FALSE(coarse.grid) << "no longer the builder's layout";
    }
    EXPECT_EQ(cracksOf(torus), 0) << "the mesh itself";
    // None coarse: the mesh's own triangles.
    const Mesh same = coarseMesh(torus, charts, noCoarseBlocks(charts));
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

// A random quadtree of blocks in one chart: each 8 x 8 block coarse, or its quarters, each
// coarse at 4 or split again into 2 x 2 blocks, each coarse or left as cells.
CoarseBlocks randomBlocks(const GridCharts& charts, std::mt19937& random) {
    CoarseBlocks coarse = noCoarseBlocks(charts);
    const GridChart& g = charts.charts[0];
    const auto set = [&](int r, int c, int size) {
        coarse[0][static_cast<std::size_t>(r * g.columns + c)] = static_cast<std::uint8_t>(size);
    };
    for (int r8 = 0; r8 + 8 <= g.rows; r8 += 8)
        for (int c8 = 0; c8 + 8 <= g.columns; c8 += 8) {
            if (random() % 3 == 0) {
                set(r8, c8, 8);
                continue;
            }
            for (int r4 = r8; r4 < r8 + 8; r4 += 4)
                for (int c4 = c8; c4 < c8 + 8; c4 += 4) {
                    if (random() % 3 == 0) {
                        set(r4, c4, 4);
                        continue;
                    }
                    for (int r2 = r4; r2 < r4 + 4; r2 += 2)
                        for (int c2 = c4; c2 < c4 + 4; c2 += 2)
                            if (random() % 2 == 0) set(r2, c2, 2);
                }
        }
    return coarse;
}

// Any mix of block sizes and cells is watertight: every vertex one side uses on an edge, the
// other uses too. The negative control: the same blocks drawn with their corners alone leave
// T-junctions, edges used once.
TEST(CoarseGrid, AnyMixOfBlockSizesAndCellsHasNoCrack) {
    std::mt19937 random(7);
    for (const Mesh& mesh :
         {procedural::torus(32, 16, 1.0f, 0.35f), procedural::uvSphere(32, 18)}) {
        const GridCharts charts = *gridCharts(mesh);
        for (int trial = 0; trial < 4; ++trial) {
            const CoarseBlocks coarse = randomBlocks(charts, random);
            const Mesh drawn = coarseMesh(mesh, charts, coarse);
            EXPECT_EQ(cracksOf(drawn), 0) << mesh.name << " trial " << trial;
            EXPECT_LT(drawn.triangleCount(), mesh.triangleCount()) << mesh.name;
            EXPECT_TRUE(verticesAreTheMeshs(drawn, mesh)) << mesh.name;

            // The control: every coarse block as its two corner triangles, the rest as cells.
            Mesh unstitched = mesh;
            unstitched.indices.clear();
            const GridChart& g = charts.charts[0];
            std::vector<char> covered(static_cast<std::size_t>(g.rows * g.columns), 0);
            for (int r = 0; r < g.rows; ++r)
                for (int c = 0; c < g.columns; ++c)
                    if (const int size = coarse[0][static_cast<std::size_t>(r * g.columns + c)]) {
                        const std::vector<ChartVertex> corners{
                            {r, c}, {r + size, c}, {r + size, c + size}, {r, c + size}};
                        for (const ChartTriangle& t : coarseBlockTriangles(corners, r, c, size))
                            for (const auto& [row, column] : t)
                                unstitched.indices.push_back(g.vertex(row, column));
                        for (int rr = r; rr < r + size; ++rr)
                            for (int cc = c; cc < c + size; ++cc)
                                covered[static_cast<std::size_t>(rr * g.columns + cc)] = 1;
                    }
            for (int r = 0; r < g.rows; ++r)
                for (int c = 0; c < g.columns; ++c)
                    if (!covered[static_cast<std::size_t>(r * g.columns + c)])
                        for (std::int32_t t : charts.trianglesOf(0, r, c))
                            for (int i = 0; i < 3; ++i)
                                unstitched.indices.push_back(mesh.indices[3 * t + i]);
            for (std::uint32_t t : charts.otherTriangles)
                for (int i = 0; i < 3; ++i)
                    unstitched.indices.push_back(mesh.indices[3 * t + i]);
            EXPECT_GT(cracksOf(unstitched), 0) << mesh.name << " trial " << trial;
        }
    }
}

// A block whose outline has more than its corners is a fan from its centre, wound as the cells;
// a locked border keeps every vertex; a block among coarse ones of its size keeps its corners.
TEST(CoarseGrid, AnOutlineWithMoreThanItsCornersMakesAFanWoundAsTheCells) {
    const Mesh plane = procedural::plane(8, 1.0f);
    const GridCharts charts = *gridCharts(plane);
    CoarseBlocks coarse = noCoarseBlocks(charts);
    coarse[0][0] = 4; // the block at (0, 0); the other cells drawn as they are
    const UsedVertices used(charts, coarse);
    const std::vector<ChartVertex> outline = blockOutline(used, 0, 0, 0, 4);
    EXPECT_EQ(outline.size(), 16u) << "two locked borders and two edges along cells";
    const std::vector<ChartTriangle> fan = coarseBlockTriangles(outline, 0, 0, 4);
    EXPECT_EQ(fan.size(), 16u);
    for (const ChartTriangle& t : fan) {
        const int cross =
            (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
        EXPECT_GT(cross, 0) << "counter-clockwise in (row, column), as a cell";
    }
    const Mesh torus = procedural::torus(32, 16, 1.0f, 0.35f);
    const GridCharts torusCharts = *gridCharts(torus);
    const UsedVertices allCoarse(torusCharts, everyBlock(torusCharts, 4));
    EXPECT_EQ(blockOutline(allCoarse, 0, 4, 28, 4).size(), 4u) << "wrapping round the seam";
    EXPECT_EQ(coarseBlockTriangles(blockOutline(allCoarse, 0, 4, 28, 4), 4, 28, 4).size(), 2u);
}

} // namespace
} // namespace shadelab
