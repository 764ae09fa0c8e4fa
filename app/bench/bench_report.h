#pragma once
// The bench's Markdown report (docs/trade.md): how it was made, a short reading of the
// numbers computed from them (so it stays true when the numbers change), the pictures and
// the tables of the shown cells.
#include <filesystem>
#include <optional>
#include <string>

#include "bench/bench_figures.h"
#include "bench/bench_run.h"

namespace shadelab::bench {

// `outDir` holds the charts; links are made relative to the report's folder, to the PNGs (the
// SVGs where `formats` has no PNG).
std::string markdownReport(const BenchResults& results, const std::filesystem::path& outDir,
                           const std::filesystem::path& reportPath, ChartFormats formats = {});

// The row of a cell, if measured.
const BenchRow* findRow(const BenchResults& results, const std::string& scene, ShadingMode mode,
                        int tessellation, render::BackendKind backend, Precision precision,
                        Size size, Interpolation interpolation = Interpolation::Perspective,
                        int lights = 1);

} // namespace shadelab::bench
