// SPDX-License-Identifier: MIT
// Error analysis (the paper's Render Analysis, and more): a fixed-point
// render against the maximum-quality one, with the figures of the contract
// (docs/DATAPATH.md "Error figures"), and the sweep over every B and rounding.
#ifndef VRC_HOST_ANALYSIS_ANALYSIS_H_
#define VRC_HOST_ANALYSIS_ANALYSIS_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/core/datapath.h"
#include "host/core/geometry.h"
#include "host/io/image.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/core/volume.h"

namespace vrc::host {

// The figures of one render against a reference, both finished the same way
// (host/io/image.h FinishImage of Normalize) and scaled to 0 .. 255.
struct ErrorFigures {
  double intensity = 0;   // I: sum over pixels of |reference RGB|
  double error = 0;       // E: sum over pixels of |reference - render|
  double er_percent = 0;  // 100 E / I (0 when both are 0)
  double max_error = 0;   // largest per-pixel |reference - render|, in levels
  double mse = 0;         // mean squared error over pixels and channels
  double psnr_db = 0;     // 10 log10(255^2 / mse); +inf when identical
  uint64_t pixels_off = 0;  // pixels with a channel more than one level off
  uint64_t pixels = 0;
};

// Throws Error when the two images differ in size.
ErrorFigures CompareRenders(const RenderResult& reference, const RenderResult& render,
                            const DisplayOptions& display = {});
ErrorFigures CompareFinished(const RgbImage& reference, const RgbImage& render);

struct AnalysisRow {
  int bits = 0;
  Rounding rounding = Rounding::kTrunc;
  ErrorFigures figures;
  double seconds = 0;  // the render's own time
};

struct AnalysisOptions {
  Direction dir;
  std::optional<ViewBasis> view;  // any view direction instead of dir
  BBox bbox;  // empty: the whole volume
  DisplayOptions display;
  int threads = 0;
  int min_bits = kMinBits, max_bits = kMaxBits;
  // docs/DATAPATH.md "Shading": every render (the maximum one and each B)
  // shaded alike, in the same mode.
  RenderMode mode = RenderMode::kComposite;
  std::shared_ptr<const ShadeSetup> shade;
  // Called with the fraction of the renders done.
  std::function<void(double)> progress;
};

// Renders at maximum quality, then at every B from min_bits to max_bits in
// both roundings (with the software engine, exact skipping on), and compares.
std::vector<AnalysisRow> Analyze(const Volume& vol, const MapTable& map,
                                 const AnalysisOptions& options);

// {"rows": [{"bits", "rounding", "er_percent", "max_error", "psnr_db",
// "pixels_off"}, ...]}; an infinite PSNR (identical images) is null.
nlohmann::json AnalysisJson(const std::vector<AnalysisRow>& rows);
std::string AnalysisTable(const std::vector<AnalysisRow>& rows);
// Er (log scale) against B, one line a rounding, through gnuplot.
void PlotAnalysis(const std::vector<AnalysisRow>& rows, const std::string& title,
                  const std::string& png_path);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_ANALYSIS_H_
