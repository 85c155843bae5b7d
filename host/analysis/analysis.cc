// SPDX-License-Identifier: MIT
#include "host/analysis/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "host/core/empty_space.h"
#include "host/engines/registry.h"
#include "host/core/error.h"
#include "host/analysis/plot.h"

namespace vrc::host {

ErrorFigures CompareFinished(const RgbImage& ref, const RgbImage& img) {
  if (ref.width != img.width || ref.height != img.height) {
    throw Error("analysis: image " + std::to_string(img.width) + "x" +
                std::to_string(img.height) + " differs from the reference's " +
                std::to_string(ref.width) + "x" + std::to_string(ref.height));
  }
  ErrorFigures f;
  f.pixels = uint64_t{ref.width} * ref.height;
  double sq = 0;
  for (uint64_t i = 0; i < f.pixels; ++i) {
    double m2 = 0, d2 = 0, dmax = 0;
    for (int c = 0; c < 3; ++c) {
      const double m = 255.0 * ref.data[3 * i + c];
      const double d = m - 255.0 * img.data[3 * i + c];
      m2 += m * m;
      d2 += d * d;
      dmax = std::max(dmax, std::fabs(d));
    }
    f.intensity += std::sqrt(m2);
    const double e = std::sqrt(d2);
    f.error += e;
    f.max_error = std::max(f.max_error, e);
    sq += d2;
    // The images are floats: allow their rounding when comparing to a level.
    if (dmax > 1.0 + 1e-4) ++f.pixels_off;
  }
  f.er_percent = f.error == 0 ? 0
                 : f.intensity > 0 ? 100.0 * f.error / f.intensity
                                   : std::numeric_limits<double>::infinity();
  f.mse = f.pixels ? sq / (3.0 * f.pixels) : 0;
  f.psnr_db = f.mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / f.mse)
                        : std::numeric_limits<double>::infinity();
  return f;
}

ErrorFigures CompareRenders(const RenderResult& reference, const RenderResult& render,
                            const DisplayOptions& display) {
  return CompareFinished(FinishImage(Normalize(reference), display),
                         FinishImage(Normalize(render), display));
}

std::vector<AnalysisRow> Analyze(const Volume& vol, const MapTable& map,
                                 const AnalysisOptions& o) {
  if (o.min_bits < kMinBits || o.max_bits > kMaxBits || o.min_bits > o.max_bits) {
    throw Error("analysis: bits " + std::to_string(o.min_bits) + " .. " +
                std::to_string(o.max_bits) + ": must lie in 8 .. 16");
  }
  RenderParams p;
  p.dir = o.dir;
  p.view = o.view;
  p.bbox = o.bbox;
  p.threads = o.threads;
  p.mode = o.mode;
  p.shade = o.shade;
  p.blocks = std::make_shared<MinMaxBlocks>(vol, o.threads);
  if (p.shaded()) p.gradients = std::make_shared<GradientVolume>(vol, o.threads);
  const int steps = 1 + 2 * (o.max_bits - o.min_bits + 1);
  int done = 0;
  auto tick = [&]() {
    if (o.progress) o.progress(static_cast<double>(++done) / steps);
  };
  EngineRequest maximum;
  maximum.quality = "maximum";
  const RenderResult reference = MakeRenderer(maximum)->Render(vol, map, p);
  const RgbImage ref = FinishImage(Normalize(reference), o.display);
  tick();
  std::vector<AnalysisRow> rows;
  for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
    for (int bits = o.min_bits; bits <= o.max_bits; ++bits) {
      EngineRequest request;  // the software engine
      request.bits = bits;
      request.rounding = RoundingName(r);
      const EngineChoice choice = ResolveEngine(request);
      p.datapath = choice.datapath;
      const RenderResult res = MakeRenderer(choice)->Render(vol, map, p);
      AnalysisRow row;
      row.bits = bits;
      row.rounding = r;
      row.figures = CompareFinished(ref, FinishImage(Normalize(res), o.display));
      row.seconds = res.stats.seconds;
      rows.push_back(row);
      tick();
    }
  }
  return rows;
}

nlohmann::json AnalysisJson(const std::vector<AnalysisRow>& rows) {
  nlohmann::json j;
  j["rows"] = nlohmann::json::array();
  for (const AnalysisRow& r : rows) {
    const ErrorFigures& f = r.figures;
    j["rows"].push_back(
        {{"bits", r.bits},
         {"rounding", RoundingName(r.rounding)},
         {"er_percent", f.er_percent},
         {"max_error", f.max_error},
         {"psnr_db", std::isfinite(f.psnr_db) ? nlohmann::json(f.psnr_db)
                                              : nlohmann::json(nullptr)},
         {"pixels_off", f.pixels_off},
         {"seconds", r.seconds}});
  }
  return j;
}

std::string AnalysisTable(const std::vector<AnalysisRow>& rows) {
  std::string s;
  char line[160];
  std::snprintf(line, sizeof line, "%4s  %-8s  %10s  %9s  %9s  %10s\n", "bits",
                "rounding", "Er %", "max err", "PSNR dB", "pixels off");
  s += line;
  for (const AnalysisRow& r : rows) {
    const ErrorFigures& f = r.figures;
    char psnr[32];
    if (std::isfinite(f.psnr_db)) {
      std::snprintf(psnr, sizeof psnr, "%9.2f", f.psnr_db);
    } else {
      std::snprintf(psnr, sizeof psnr, "%9s", "inf");
    }
    std::snprintf(line, sizeof line, "%4d  %-8s  %10.4f  %9.3f  %s  %10llu\n", r.bits,
                  RoundingName(r.rounding), f.er_percent, f.max_error, psnr,
                  static_cast<unsigned long long>(f.pixels_off));
    s += line;
  }
  return s;
}

void PlotAnalysis(const std::vector<AnalysisRow>& rows, const std::string& title,
                  const std::string& png_path) {
  Plot p;
  p.title = title;
  p.xlabel = "accumulator bits B";
  p.ylabel = "Er against maximum quality (%)";
  p.log_y = true;
  p.xmin = kMinBits - 0.5;
  p.xmax = kMaxBits + 0.5;
  double lo = std::numeric_limits<double>::infinity();
  for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
    PlotSeries s;
    s.title = RoundingName(r);
    s.style = PlotStyle::kLinesPoints;
    s.color = r == Rounding::kTrunc ? "#c00000" : "#0060c0";
    s.point_type = r == Rounding::kTrunc ? 7 : 5;
    for (const AnalysisRow& row : rows) {
      // A log axis cannot show 0: identical renders sit at the floor.
      if (row.rounding != r || !(row.figures.er_percent > 0)) continue;
      s.x.push_back(row.bits);
      s.y.push_back(row.figures.er_percent);
      lo = std::min(lo, row.figures.er_percent);
    }
    if (!s.x.empty()) p.series.push_back(s);
  }
  if (p.series.empty()) {
    // Every render identical to the reference: draw the floor.
    PlotSeries s;
    s.title = "no error at any B";
    s.x = {static_cast<double>(kMinBits), static_cast<double>(kMaxBits)};
    s.y = {1e-6, 1e-6};
    p.series.push_back(s);
  }
  PlotSeries half;
  half.title = "0.5 % (the paper's 12-bit claim)";
  half.x = {static_cast<double>(kMinBits), static_cast<double>(kMaxBits)};
  half.y = {0.5, 0.5};
  half.color = "#808080";
  half.line_width = 1;
  p.series.push_back(half);
  RenderPlot(p, png_path, 800, 560);
}

}  // namespace vrc::host
