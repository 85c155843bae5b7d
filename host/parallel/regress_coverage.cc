// SPDX-License-Identifier: MIT
#include "host/parallel/regress_coverage.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "host/core/error.h"
#include "host/core/subprocess.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/engines/rtl/rtl_rc_engine.h"

namespace vrc::host {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

#ifndef VRC_VERILATOR_COVERAGE
#define VRC_VERILATOR_COVERAGE "verilator_coverage"
#endif

// The verilator_coverage of the Verilator the models were built with, when
// it is there, else the one on PATH ("" when neither is).
std::string Tool() {
  const std::string built = VRC_VERILATOR_COVERAGE;
  if (built.find('/') != std::string::npos && OnPath(built)) return built;
  return OnPath("verilator_coverage") ? "verilator_coverage" : "";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last lines of a tool's log, for the one-line error.
std::string Tail(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  const size_t nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

json Pair(uint64_t covered, uint64_t total) {
  return json{{"covered", covered}, {"total", total}};
}

// A source file as the summary names it: from its rtl/ folder on.
std::string ShortName(const std::string& f) {
  const size_t at = f.rfind("/rtl/");
  return at == std::string::npos ? f : f.substr(at + 1);
}

// The figures verilator_coverage --annotate prints: 5.006 "Total coverage
// (N/M) P%" over annotated line columns; 5.050 and later "lines with all
// attached points covered : P% (N/M)" and a summary by kind.
json ToolFigures(const std::string& out) {
  json j;
  std::smatch m;
  static const std::regex total(R"(Total coverage \((\d+)/(\d+)\))");
  static const std::regex lines(
      R"(lines with all attached points covered\s*:\s*[0-9.]+%\s*\(\s*(\d+)/\s*(\d+)\))");
  static const std::regex kind(
      R"(^\s*([a-z_]+)\s*:\s*[0-9.]+%\s*\(\s*(\d+)/\s*(\d+)\))");
  if (std::regex_search(out, m, total) || std::regex_search(out, m, lines)) {
    j["annotated_lines"] = Pair(std::stoull(m[1]), std::stoull(m[2]));
  } else {
    j["annotated_lines"] = nullptr;
  }
  std::stringstream ss(out);
  std::string line;
  json kinds = json::object();
  while (std::getline(ss, line)) {
    if (std::regex_search(line, m, kind)) {
      kinds[m[1].str()] = Pair(std::stoull(m[2]), std::stoull(m[3]));
    }
  }
  if (!kinds.empty()) j["summary"] = kinds;
  return j;
}

}  // namespace

void CheckCoverageSweep(const Sweep& s, const std::string& where) {
  for (const std::string& e : s.engines) {
    if (e != "rtl") {
      throw Error("--coverage: " + where + ": engines \"" + e +
                  "\": only the rtl engine has coverage models");
    }
  }
  for (const std::string& c : s.cores) {
    if (c != "single" && c != "raycast") {
      throw Error("--coverage: " + where + ": cores \"" + c +
                  "\": only the single and the ray-casting core have coverage models");
    }
    const std::vector<int> widths =
        c == "raycast" ? RtlRaycastCoverageWidths() : RtlCoverageWidths();
    std::string built;
    for (int w : widths) built += (built.empty() ? "" : ", ") + std::to_string(w);
    if (built.empty())
      built =
          "none: configure with -DVRC_REGRESS_COVERAGE=ON and "
          "VRC_COVERAGE_WIDTHS among VRC_RTL_WIDTHS";
    for (int b : s.bits) {
      if (std::find(widths.begin(), widths.end(), b) == widths.end()) {
        throw Error("--coverage: " + where + ": bits " + std::to_string(b) +
                    ": no coverage model of that width in this build" +
                    (c == "raycast" ? " of the ray-casting core" : "") + " (built: " + built +
                    "; VRC_COVERAGE_WIDTHS)");
      }
    }
  }
  for (const std::string& f : s.faults) {
    if (f != "none") {
      throw Error("--coverage: " + where + ": faults \"" + f +
                  "\": a fault's case runs on the checked model, which has no "
                  "coverage");
    }
  }
  if (Tool().empty()) {
    throw Error(
        "--coverage: verilator_coverage not found on PATH (it comes with "
        "Verilator: "
        "scripts/install-deps.sh)");
  }
}

std::string CaseCoveragePath(const std::string& dir, const Case& c) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char ch : c.Id()) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char name[32];
  std::snprintf(name, sizeof name, "case_%016llx.dat",
                static_cast<unsigned long long>(h));
  return dir + "/cases/" + name;
}

json MergeCoverage(const std::string& dir, const std::vector<Case>& cases) {
  const std::string tool = Tool();
  if (tool.empty()) throw Error(dir + ": verilator_coverage not found on PATH");
  std::vector<std::string> args = {tool, "--write", dir + "/merged.dat"};
  size_t merged = 0;
  for (const Case& c : cases) {
    const std::string p = CaseCoveragePath(dir, c);
    if (fs::exists(p)) {
      args.push_back(p);
      ++merged;
    }
  }
  json j;
  j["folder"] = dir;
  j["cases"] = merged;
  if (merged == 0) return j;
  const std::string merge_log = dir + "/merge.log",
                    annotate_log = dir + "/annotate.log";
  if (RunLogged(args, merge_log) != 0) {
    throw Error(dir + "/merged.dat: verilator_coverage --write failed: " +
                Tail(Slurp(merge_log)));
  }
  std::error_code ec;
  fs::remove_all(dir + "/annotated", ec);
  if (RunLogged({tool, "--annotate", dir + "/annotated", "--annotate-min", "1",
           dir + "/merged.dat"},
          annotate_log) != 0) {
    throw Error(dir + "/annotated: verilator_coverage --annotate failed: " +
                Tail(Slurp(annotate_log)));
  }
  j["merged"] = dir + "/merged.dat";
  j["annotated"] = dir + "/annotated";
  // The points of the merged file, one "C '<fields>' count" a line.
  std::map<std::string, std::pair<uint64_t, uint64_t>> kinds, files;
  uint64_t covered = 0, total = 0;
  std::vector<std::string> never;
  json user = json::object();
  std::ifstream in(dir + "/merged.dat", std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("C '", 0) != 0) continue;
    const size_t end = line.rfind("' ");
    if (end == std::string::npos || end < 3) continue;
    const uint64_t count = std::strtoull(line.c_str() + end + 2, nullptr, 10);
    std::map<std::string, std::string> f;
    std::stringstream body(line.substr(3, end - 3));
    std::string kv;
    while (std::getline(body, kv, '\x01')) {
      const size_t sep = kv.find('\x02');
      if (sep != std::string::npos) f[kv.substr(0, sep)] = kv.substr(sep + 1);
    }
    std::string kind = f["page"].substr(0, f["page"].find('/'));
    if (kind.rfind("v_", 0) == 0) kind = kind.substr(2);
    const bool hit = count > 0;
    ++total;
    covered += hit;
    kinds[kind].first += hit;
    ++kinds[kind].second;
    const std::string file = ShortName(f["f"]);
    files[file].first += hit;
    ++files[file].second;
    if (kind == "user") {
      const std::string name =
          f.count("h") ? f["h"] : file + ":" + f["l"] + " " + f["o"];
      user[name] = count;
      if (!hit) never.push_back(name);
    }
  }
  j["points"] = Pair(covered, total);
  j["kinds"] = json::object();
  for (const auto& [k, v] : kinds) j["kinds"][k] = Pair(v.first, v.second);
  j["files"] = json::object();
  for (const auto& [k, v] : files) j["files"][k] = Pair(v.first, v.second);
  j["cover_points"] = user;
  j["never_hit"] = never;
  j["verilator_coverage"] = ToolFigures(Slurp(annotate_log));
  j["verilator_coverage"]["tool"] = tool;
  return j;
}

std::string CoverageLine(const json& s) {
  if (s.value("cases", 0) == 0)
    return "regress: coverage: no case wrote a coverage file";
  auto pc = [](const json& p) {
    const double t = p["total"].get<double>();
    char b[64];
    std::snprintf(b, sizeof b, "%llu/%llu (%.1f %%)",
                  static_cast<unsigned long long>(p["covered"].get<uint64_t>()),
                  static_cast<unsigned long long>(p["total"].get<uint64_t>()),
                  t > 0 ? 100.0 * p["covered"].get<double>() / t : 0.0);
    return std::string(b);
  };
  std::string out = "regress: coverage of " +
                    std::to_string(s["cases"].get<size_t>()) +
                    " cases: " + pc(s["points"]) + " points";
  std::string by;
  for (const auto& [k, v] : s["kinds"].items())
    by += (by.empty() ? "" : ", ") + k + " " + pc(v);
  if (!by.empty()) out += " (" + by + ")";
  const json& never = s["never_hit"];
  if (never.empty()) {
    out += "; every functional cover point hit";
  } else {
    out += "; never hit " + std::to_string(never.size()) + " of " +
           std::to_string(s["cover_points"].size()) + " cover points:";
    for (const json& n : never) out += " " + n.get<std::string>();
  }
  out += "; " + s["merged"].get<std::string>() + ", " +
         s["annotated"].get<std::string>() + "/";
  return out;
}

}  // namespace vrc::host
