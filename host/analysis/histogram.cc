#include "host/analysis/histogram.h"

#include "host/core/error.h"
#include "host/analysis/plot.h"

namespace vrc::host {

Histogram ComputeHistogram(const Volume& v, uint32_t bins,
                           const std::string& option) {
  const uint32_t range = 1u << v.bits();
  if (bins == 0 || bins > range) {
    throw Error(option + " " + std::to_string(bins) + ": must be 1.." +
                std::to_string(range) + " for " + std::to_string(v.bits()) +
                "-bit data");
  }
  std::vector<uint64_t> per_value(range, 0);
  const uint16_t* d = v.data();
  uint64_t above = 0;
  for (uint64_t i = 0; i < v.size(); ++i) {
    if (d[i] < range) ++per_value[d[i]];
    else ++above;  // a loaded volume has none: LoadVdt refuses them
  }
  Histogram h;
  h.bits = v.bits();
  h.total = v.size();
  bool any = false;
  for (uint32_t x = 0; x < range; ++x) {
    if (!per_value[x]) continue;
    if (!any) h.min = x;
    h.max = x;
    any = true;
  }
  if (above) throw FileError(option, "data", "", "voxels at or above 2^bits");
  h.bins.resize(bins);
  for (uint32_t i = 0; i < bins; ++i) {
    HistogramBin& b = h.bins[i];
    b.lo = static_cast<uint32_t>(uint64_t{i} * range / bins);
    b.hi = static_cast<uint32_t>(uint64_t{i + 1} * range / bins) - 1;
    for (uint32_t x = b.lo; x <= b.hi; ++x) b.count += per_value[x];
  }
  return h;
}

void PlotHistogram(const Histogram& h, const std::string& title, bool log_y,
                   const std::string& png_path, int width, int height) {
  Plot p;
  p.title = title;
  p.xlabel = "voxel value";
  p.ylabel = log_y ? "voxels (log scale)" : "voxels";
  p.log_y = log_y;
  p.key = "off";
  p.xmin = 0;
  p.xmax = static_cast<double>(1u << h.bits);
  if (!log_y) p.ymin = 0;
  PlotSeries s;
  s.style = PlotStyle::kBoxes;
  s.color = "#3060a0";
  for (const HistogramBin& b : h.bins) {
    // A log axis has no place for 0: empty bins are simply not drawn.
    if (log_y && b.count == 0) continue;
    s.x.push_back((double(b.lo) + double(b.hi) + 1) / 2);
    s.y.push_back(static_cast<double>(b.count));
    s.widths.push_back(double(b.hi) - double(b.lo) + 1);
  }
  if (log_y) {
    p.ymin = 0.5;
    if (s.x.empty()) p.ymax = 10;
  }
  p.series.push_back(std::move(s));
  RenderPlot(p, png_path, width, height);
}

}  // namespace vrc::host
