// SPDX-License-Identifier: MIT
// vrc regress: a sweep of cases, each an engine under test checked against
// the software engine bit for bit, on a thread pool or over MPI ranks.
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "host/cli/commands.h"
#include "host/core/datapath.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/shade_options.h"
#include "host/core/thread_pool.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "host/engines/registry.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/parallel/agree.h"
#include "host/parallel/comm.h"
#include "host/parallel/regress.h"
#include "host/parallel/regress_coverage.h"
#include "host/parallel/sweep.h"

namespace vrc::cli {

namespace {

using host::Error;
using host::UsageError;

struct RegressArgs {
  std::string sweep_file, out;
  std::vector<std::string> volumes, maps, engines, cores, roundings, dirs, views, faults;
  std::vector<std::string> shades, modes;  // docs/DATAPATH.md "Shading"
  std::vector<std::string> skips, terminations;
  std::vector<int> bits;
  bool resume = false, rerun_failed = false, no_progress = false, coverage = false;
  int threads = 0;
};

// The lists the options give, checked as option values (bad usage, exit 2);
// the sweep's own checks (a volume or map file missing: 1) come after.
void CheckOptionLists(const RegressArgs& a) {
  for (const std::string& e : a.engines) {
    if (e != "rtl" && e != "systemc" && e != "software") {
      throw UsageError("--engines '" + e + "': expected rtl, systemc or software");
    }
  }
  // The rtl engine's cores (the registry's: single, interleaved, improved).
  const host::EngineInfo* rtl = host::FindEngine("rtl");
  for (const std::string& c : a.cores) {
    bool known = false;
    for (const host::CoreInfo& k : rtl->cores) known = known || k.name == c;
    if (!known) throw UsageError("--cores '" + c + "': expected " + host::CoreNames(*rtl));
  }
  for (int b : a.bits) host::AsUsageError([&] { host::Volume::CheckBits(b, "--bits"); });
  for (const std::string& r : a.roundings) host::ParseRounding(r, "--roundings");
  for (const std::string& d : a.dirs) host::ParseDirection(d, "--dirs");
  for (const std::string& v : a.views) host::ParseView(v, "--views");
  for (const std::string& f : a.faults) {
    if (f != "none") host::AsUsageError([&] { host::ParseFaultSpec(f, "--faults"); });
  }
  for (const std::string& sh : a.shades) {
    const host::ShadeText t =
        host::AsUsageError([&] { return host::ParseShadeSpec(sh, "--shades"); });
    try {
      host::ParseShadeRequest(t);
    } catch (const UsageError& e) {
      throw UsageError("--shades '" + sh + "': " + e.what());
    }
  }
  for (const std::string& m : a.modes) host::ParseRenderMode(m, "--modes");
  for (const std::string& k : a.skips) {
    if (k != "on" && k != "off") throw UsageError("--skips '" + k + "': expected on or off");
  }
  for (const std::string& t : a.terminations) {
    host::AsUsageError([&] { host::ParseTermination(t, "--terminations"); });
  }
}

// The sweep of the file, with any list an option gives in its place.
host::Sweep SweepOf(const RegressArgs& a, std::string* where) {
  host::Sweep s;
  *where = "options";
  if (!a.sweep_file.empty()) {
    std::ifstream in(a.sweep_file);
    if (!in) throw Error(a.sweep_file + ": cannot open it");
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().size() > (1u << 20)) throw Error(a.sweep_file + ": over 1 MiB: not a sweep");
    s = host::ParseSweep(ss.str(), a.sweep_file);
    *where = a.sweep_file;
  }
  if (!a.volumes.empty()) s.volumes = a.volumes;
  if (!a.maps.empty()) s.maps = a.maps;
  if (!a.engines.empty()) s.engines = a.engines;
  if (!a.cores.empty()) s.cores = a.cores;
  if (!a.bits.empty()) s.bits = a.bits;
  if (!a.roundings.empty()) s.roundings = a.roundings;
  // The orientations as one list: --dirs or --views alone replaces both.
  if (!a.dirs.empty() || !a.views.empty()) {
    s.dirs = a.dirs;
    s.views = a.views;
  }
  if (!a.faults.empty()) s.faults = a.faults;
  if (!a.shades.empty()) s.shades = a.shades;
  if (!a.modes.empty()) s.modes = a.modes;
  if (!a.skips.empty()) s.skips = a.skips;
  if (!a.terminations.empty()) s.terminations = a.terminations;
  return s;
}

// The cases of the sweep, checked before any runs.
std::vector<host::Case> CasesOf(const RegressArgs& a) {
  if (a.out.empty()) throw UsageError("--out DIR: needed (results.json, results.xml, traces/)");
  if (a.resume && a.rerun_failed) throw UsageError("--resume: not with --rerun-failed");
  CheckOptionLists(a);
  std::string where;
  const host::Sweep s = SweepOf(a, &where);
  // A product of the options too big to run is bad usage (exit 2); of a
  // file, a bad file (ExpandSweep refuses it, exit 1).
  const uint64_t count = host::CountCases(s);
  if (where == "options" && count > host::kMaxSweepCases) {
    throw CLI::ValidationError("regress: the options make " + std::to_string(count) +
                               " cases: above the limit of " +
                               std::to_string(host::kMaxSweepCases) + " a sweep");
  }
  std::vector<host::Case> cases = host::ExpandSweep(s, where);
  if (a.coverage) host::CheckCoverageSweep(s, where);
  return cases;
}

int Run(const RegressArgs& a) {
  host::Comm comm;
  // Every rank checks the sweep; the first refusal stops them all (rank 0
  // says it, with its own exit code), and then every rank must have the
  // same cases: a rank's own copy of the sweep file could differ.
  std::vector<host::Case> cases;
  std::exception_ptr refused;
  std::string mine;
  try {
    cases = CasesOf(a);
  } catch (const std::exception& e) {
    refused = std::current_exception();
    mine = *e.what() ? e.what() : "failed";
  }
  const std::string first = comm.FirstError(mine);
  if (refused) std::rethrow_exception(refused);
  if (!first.empty()) throw Error(first);
  std::string ids;
  for (const host::Case& c : cases) ids += c.Id() + "\n";
  char digest[64];
  std::snprintf(digest, sizeof digest, "%zu cases, %016llx", cases.size(),
                static_cast<unsigned long long>(host::Digest(ids.data(), ids.size())));
  const std::string diff = host::Disagreement(comm, "sweep", digest);
  if (!diff.empty()) throw Error(diff);
  if (comm.rank() == 0) {
    std::fprintf(stderr, "regress: %zu cases on %d %s\n", cases.size(),
                 comm.size() > 1 ? comm.size() : host::ResolveThreads(a.threads),
                 comm.size() > 1 ? "ranks" : "threads");
  }
  host::RegressOptions o;
  o.out_dir = a.out;
  o.resume = a.resume;
  o.rerun_failed = a.rerun_failed;
  o.threads = a.threads;
  o.progress = !a.no_progress;
  o.coverage = a.coverage;
  const int failed = host::RunRegress(comm, cases, o);
  if (comm.rank() == 0) {
    std::printf("regress: %zu cases, %d failed; %s/results.json, %s/results.xml\n", cases.size(),
                failed, a.out.c_str(), a.out.c_str());
  }
  return failed ? 1 : 0;
}

}  // namespace

void RegisterRegress(CLI::App& app) {
  auto args = std::make_shared<RegressArgs>();
  CLI::App* c = app.add_subcommand(
      "regress", "a sweep of cases, each checked against the software engine bit for bit");
  c->add_option("sweep", args->sweep_file,
                "sweep file (JSON: lists volumes, maps, engines, cores, bits, roundings, "
                "dirs, views, faults, shades, modes, skips, terminations); the options below "
                "give or replace lists");
  c->add_option("--out", args->out,
                "folder of results.json, results.xml (JUnit), traces/ (and coverage/)");
  c->add_option("--volumes", args->volumes,
                "files, or generators sphere:N onion:N marschner-lobb:N blobs:N:SEED")
      ->delimiter(',');
  c->add_option("--maps", args->maps, "map files, or auto (default)")->delimiter(',');
  c->add_option("--engines", args->engines, "rtl (default), systemc, software")->delimiter(',');
  c->add_option("--cores", args->cores,
                "rtl: single (default), interleaved, improved, raycast (views only)")
      ->delimiter(',');
  c->add_option("--bits", args->bits, "widths 8..16 (default 12)")
      ->delimiter(',')
      ->check(CLI::Range(host::kMinBits, host::kMaxBits));
  c->add_option("--roundings", args->roundings, "trunc (default), nearest")->delimiter(',');
  c->add_option("--dirs", args->dirs,
                "directions (default +z; --dirs or --views replaces both lists)")
      ->delimiter(',');
  c->add_option("--views", args->views,
                "any view directions AZ,EL in degrees, separated by ';' or given once "
                "each (e.g. --views '30,20;-45,10'); each checked against the software "
                "engine at the same view")
      ->delimiter(';');
  c->add_option("--faults", args->faults, "rtl: none (default) or KIND:REG:BIT@SAMPLE")
      ->delimiter(',');
  c->add_option("--shades", args->shades,
                "shadings, separated by ';': off (default), or terms joined by + of on, "
                "two-sided, light=AZ,EL, material=ka,kd,ks,p, go=PRESET|FILE.csv (e.g. "
                "--shades 'off;on;on+light=-90,0+two-sided;go=edges'); shaded cases only on "
                "engines with a shading stage, never with mip/minip")
      ->delimiter(';');
  c->add_option("--modes", args->modes, "composite (default), mip, minip")->delimiter(',');
  c->add_option("--skips", args->skips, "empty-space skipping: on (default), off (brute force)")
      ->delimiter(',');
  c->add_option("--terminations", args->terminations,
                "early ray termination: exact (default: no threshold), or lossy thresholds "
                "in (0, 1] as --ert-threshold (e.g. exact,0.5); composite only")
      ->delimiter(',');
  c->add_flag("--coverage", args->coverage,
              "run the rtl cases on the coverage model (line, toggle and functional "
              "coverage of rtl/): one file a case in coverage/cases/, merged by "
              "verilator_coverage into coverage/merged.dat and coverage/annotated/, the "
              "summary in results.json; the single or the ray-casting core, widths of "
              "VRC_COVERAGE_WIDTHS, no faults");
  c->add_flag("--resume", args->resume, "skip the cases results.json already has");
  c->add_flag("--rerun-failed", args->rerun_failed, "run again only the cases that failed");
  c->add_option("--threads", args->threads, "one process: cases at once (0 = all cores)");
  c->add_flag("--no-progress", args->no_progress, "no progress lines on stderr");
  c->callback([args]() {
    const int rc = Run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vrc::cli
