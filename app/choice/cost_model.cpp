#include "choice/cost_model.h"

#include "core/error.h"

namespace shadelab::choice {

// Fitted by bench::fitCostModel to docs/trade/bench.json (the bench's full matrix on this
// 2-core machine, Mesa 22.3.6 llvmpipe): {fixed ms, ms per triangle, ms per covered pixel}.
// Refit after a new bench run: the test CostModel.ConstantsAreTheFitOfTheCommittedBench
// prints the values it expects.
const CostModel& measuredCostModel(std::string_view backend) {
    static const CostModel egl{
        {0.1526, 0.000129, 4.945e-06}, // flat
        {0.1407, 0.0001018, 5.156e-06}, // gouraud
        {0.2516, 8.325e-05, 1.688e-05}, // phong
    };
    static const CostModel osmesa{
        {0.1433, 0.0001343, 4.948e-06}, // flat
        {0.1394, 0.0001003, 5.205e-06}, // gouraud
        {0.2442, 7.939e-05, 1.683e-05}, // phong
    };
    static const CostModel cpu{
        {0.3863, 0.0002412, 1.402e-05}, // flat
        {0.1423, 0.0001292, 1.549e-05}, // gouraud
        {0, 0.0001187, 4.92e-05}, // phong
    };
    if (backend == "egl") return egl;
    if (backend == "osmesa") return osmesa;
    if (backend == "cpu") return cpu;
    throw Error("no cost model for the {} backend (--mode auto draws on egl, osmesa or cpu)", backend);
}

} // namespace shadelab::choice
