#include "choice/cost_model.h"

#include "core/error.h"

namespace shadelab::choice {

// Fitted by bench::fitCostModel to docs/trade/cost-model.json (the one-light highp perspective
// cells of session 7's full bench run on this 2-core machine, Mesa 22.3.6 llvmpipe): the
// frame's ms, then {ms per triangle, ms per covered pixel} for flat, Gouraud and Phong. The
// test CostModel.ConstantsAreTheFitOfTheCommittedBench refits that file and prints the values
// it expects; a later run is not refitted blindly (docs/auto.md, "The cost model", says why).
const CostModel& measuredCostModel(std::string_view backend) {
    static const CostModel egl{0.1542, {0.000129, 4.935e-06}, {0.0001018, 5.07e-06}, {8.338e-05, 1.754e-05}};
    static const CostModel osmesa{0.1488, {0.0001343, 4.913e-06}, {0.0001002, 5.145e-06}, {7.951e-05, 1.748e-05}};
    static const CostModel cpu{0.2178, {0.0002429, 1.51e-05}, {0.000129, 1.493e-05}, {0.0001184, 4.749e-05}};
    if (backend == "egl") return egl;
    if (backend == "osmesa") return osmesa;
    if (backend == "cpu") return cpu;
    throw Error("no cost model for the {} backend (--mode auto draws on egl, osmesa or cpu)", backend);
}

} // namespace shadelab::choice
