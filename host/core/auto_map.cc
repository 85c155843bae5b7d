// SPDX-License-Identifier: MIT
#include "host/core/auto_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host/core/datapath.h"
#include "host/core/error.h"

namespace vrc::host {

std::vector<uint64_t> ValueCounts(const Volume& v) {
  std::vector<uint64_t> counts(size_t{1} << v.bits(), 0);
  const uint16_t* d = v.data();
  const uint32_t max = v.max_value();
  for (uint64_t i = 0; i < v.size(); ++i) ++counts[d[i] > max ? max : d[i]];
  return counts;
}

namespace {

// The smallest value whose cumulative count reaches rank (1-based) among
// the counts from `from` on.
uint32_t ValueAtRank(const std::vector<uint64_t>& counts, uint32_t from,
                     uint64_t rank) {
  uint64_t sum = 0;
  for (uint32_t x = from; x < counts.size(); ++x) {
    sum += counts[x];
    if (sum >= rank && counts[x]) return x;
  }
  return static_cast<uint32_t>(counts.size() - 1);
}

// Nearest-rank percentile p (0..100) of the counts from `from` on.
uint32_t Percentile(const std::vector<uint64_t>& counts, uint32_t from, double p) {
  uint64_t n = 0;
  for (uint32_t x = from; x < counts.size(); ++x) n += counts[x];
  if (n == 0) return from;
  uint64_t rank = static_cast<uint64_t>(std::ceil(p / 100.0 * double(n)));
  if (rank < 1) rank = 1;
  return ValueAtRank(counts, from, rank);
}

// Makes lo < hi inside 0 .. max.
void Widen(Window* w, uint32_t max) {
  if (w->hi > max) w->hi = max;
  if (w->lo < w->hi) return;
  if (w->lo >= max) {
    w->lo = max - 1;
    w->hi = max;
  } else {
    w->hi = w->lo + 1;
  }
}

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out);
}

}  // namespace

uint32_t OtsuThreshold(const std::vector<uint64_t>& counts) {
  double total = 0, sum = 0;
  for (size_t x = 0; x < counts.size(); ++x) {
    total += double(counts[x]);
    sum += double(x) * double(counts[x]);
  }
  double w0 = 0, sum0 = 0, best = -1;
  uint32_t t = 0;
  for (size_t x = 0; x + 1 < counts.size(); ++x) {
    w0 += double(counts[x]);
    sum0 += double(x) * double(counts[x]);
    const double w1 = total - w0;
    if (w0 == 0 || w1 == 0) continue;
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      t = static_cast<uint32_t>(x);
    }
  }
  return t;
}

Window AutoWindow(const Volume& v) { return AutoWindowOfCounts(ValueCounts(v)); }

Window AutoWindowOfCounts(const std::vector<uint64_t>& counts) {
  uint32_t lo = 0, hi = 0;
  bool any = false;
  for (uint32_t x = 0; x < counts.size(); ++x) {
    if (!counts[x]) continue;
    if (!any) lo = x;
    hi = x;
    any = true;
  }
  Window w;
  const uint32_t t = OtsuThreshold(counts);
  uint64_t above = 0;
  for (size_t x = t + 1; x < counts.size(); ++x) above += counts[x];
  if (hi > lo && above > 0) {
    w.lo = t;
    w.hi = Percentile(counts, t + 1, 99.5);
    w.method = "auto: Otsu threshold of the histogram to the 99.5th percentile above it";
  } else {
    w.lo = lo;
    w.hi = hi;
    w.method = "auto: the data's min .. max";
  }
  Widen(&w, static_cast<uint32_t>(counts.size() - 1));
  return w;
}

Window PercentileWindow(const Volume& v, double p_lo, double p_hi) {
  const std::vector<uint64_t> counts = ValueCounts(v);
  Window w;
  w.lo = Percentile(counts, 0, p_lo);
  w.hi = Percentile(counts, 0, p_hi);
  char buf[96];
  std::snprintf(buf, sizeof buf, "percentiles %g,%g", p_lo, p_hi);
  w.method = buf;
  Widen(&w, v.max_value());
  return w;
}

Window ParseWindow(const std::string& text, int bits, const std::string& option,
                   const std::string& data) {
  const size_t colon = text.find(':');
  double lo, hi;
  if (colon == std::string::npos || !ParseNumber(text.substr(0, colon), &lo) ||
      !ParseNumber(text.substr(colon + 1), &hi) || lo != std::floor(lo) ||
      hi != std::floor(hi)) {
    throw UsageError(option + " '" + text + "': expected LO:HI, two whole numbers");
  }
  const double max = double((1u << bits) - 1);
  for (double x : {lo, hi}) {
    if (x < 0 || x > max) {
      throw UsageError(option + " '" + text + "': " + std::to_string(int64_t(x)) +
                  " is outside 0.." + std::to_string(int64_t(max)) + ", the " +
                  std::to_string(bits) + "-bit values of " + data);
    }
  }
  if (!(lo < hi)) {
    throw UsageError(option + " '" + text + "': LO must be below HI");
  }
  Window w;
  w.lo = static_cast<uint32_t>(lo);
  w.hi = static_cast<uint32_t>(hi);
  w.method = option;
  return w;
}

Window ParseWindow(const std::string& text, const Volume& v, const std::string& option,
                   const std::string& data) {
  const ValueMapping m = ValueMappingOf(v);
  const size_t colon = text.find(':');
  double lo = 0, hi = 0;
  if (colon == std::string::npos || !ParseNumber(text.substr(0, colon), &lo) ||
      !ParseNumber(text.substr(colon + 1), &hi) ||
      (m.whole && (lo != std::floor(lo) || hi != std::floor(hi)))) {
    throw UsageError(option + " '" + text + "': expected LO:HI, two " +
                     (m.whole ? "whole numbers" : "numbers"));
  }
  if (!(lo < hi)) {
    throw UsageError(option + " '" + text + "': reversed (LO must be below HI)");
  }
  const double max = v.max_value();
  if (m.whole) {  // the values an integer type can have
    const double type_lo = m.Value(0), type_hi = m.Value(max);
    for (double x : {lo, hi}) {
      if (x < type_lo || x > type_hi) {
        throw UsageError(option + " '" + text + "': " + m.Text(x) + " is outside " +
                         m.Text(type_lo) + ".." + m.Text(type_hi) + ", the values " +
                         v.provenance.source_type + " data can have (" + data + ")");
      }
    }
  }
  const VolumeStats s = ComputeStats(v);
  const double dlo = m.Value(s.min), dhi = m.Value(s.max);
  if (!(hi > dlo && lo < dhi) && !(s.min == s.max && lo <= dlo && hi >= dhi)) {
    throw UsageError(option + " " + text + ": outside the data's values " + m.Text(dlo) +
                     ".." + m.Text(dhi) + " (" + data + ")");
  }
  Window w;
  w.lo = static_cast<uint32_t>(std::min(std::max(m.Stored(lo), 0.0), max));
  w.hi = static_cast<uint32_t>(std::min(std::max(m.Stored(hi), 0.0), max));
  w.method = option + " " + text;
  Widen(&w, v.max_value());
  return w;
}

void ParsePercentiles(const std::string& text, const std::string& option,
                      double* p_lo, double* p_hi) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || !ParseNumber(text.substr(0, comma), p_lo) ||
      !ParseNumber(text.substr(comma + 1), p_hi)) {
    throw UsageError(option + " '" + text + "': expected P1,P2 (two numbers)");
  }
  for (double p : {*p_lo, *p_hi}) {
    if (p < 0 || p > 100) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", p);
      throw UsageError(option + " '" + text + "': " + buf + " is outside 0..100");
    }
  }
  if (!(*p_lo < *p_hi)) {
    throw UsageError(option + " '" + text + "': reversed (P1 must be below P2)");
  }
}

MapTable WindowedPreset(const std::string& name, int bits, const Window& w) {
  MapTable m = PresetMap(name, bits);  // checks the name and bits
  const uint32_t size = m.size();
  if (!(w.lo < w.hi) || w.hi >= size) {
    throw Error("window " + std::to_string(w.lo) + ":" + std::to_string(w.hi) +
                ": must be LO < HI within 0.." + std::to_string(size - 1));
  }
  const uint64_t span = w.hi - w.lo;
  for (MapComponent c : {MapComponent::kR, MapComponent::kG, MapComponent::kB}) {
    std::vector<ControlPoint> pts = PresetCurve(name, c, bits);
    for (ControlPoint& p : pts) {
      p.value = w.lo + static_cast<uint32_t>((uint64_t{p.value} * span +
                                              (size - 1) / 2) / (size - 1));
    }
    // Squeezing may merge neighbouring points; keep values increasing.
    std::vector<ControlPoint> clean;
    for (const ControlPoint& p : pts) {
      if (clean.empty() || p.value > clean.back().value) clean.push_back(p);
    }
    SetCurve(m, c, clean);
  }
  const uint32_t top = PresetCurve(name, MapComponent::kA, bits).back().level;
  SetCurve(m, MapComponent::kA, {{w.lo, 0}, {w.hi, top}});
  return m;
}

std::string WindowText(const Window& w) {
  return "window " + std::to_string(w.lo) + ":" + std::to_string(w.hi) + " (" +
         w.method + ")";
}

std::string WindowText(const Window& w, const ValueMapping& m) {
  if (m.identity()) return WindowText(w);
  return "window " + m.Text(m.Value(w.lo)) + ":" + m.Text(m.Value(w.hi)) + " (stored " +
         std::to_string(w.lo) + ":" + std::to_string(w.hi) + ") (" + w.method + ")";
}

MapTable AutoMap(const Volume& v, Window* chosen) {
  const Window w = AutoWindow(v);
  if (chosen) *chosen = w;
  return WindowedPreset("gray", v.bits(), w);
}

void MakeOpaqueForMip(MapTable* map) {
  for (uint32_t v = 0; v < map->size(); ++v) {
    const uint32_t e = map->entry(v);
    map->set_entry(v, (e & 0xffffffu) | (EntryA(e) > 0 ? uint32_t{128} << 24 : 0));
  }
}

}  // namespace vrc::host
