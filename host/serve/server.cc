#include "host/serve/server.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <list>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "host/analysis/analysis.h"
#include "host/core/atomic_file.h"
#include "host/core/datapath.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/analysis/histogram.h"
#include "host/serve/http_front.h"
#include "host/io/image.h"
#include "host/core/auto_map.h"
#include "host/io/load_volume.h"
#include "host/core/view_fit.h"
#include "host/core/map_table.h"
#include "host/analysis/plot.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/core/volume.h"
#include "host/serve/web_assets.h"

namespace vrc::host {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// An HTTP failure with its status; 400s name the parameter and its value.
class HttpError : public Error {
 public:
  HttpError(int status, const std::string& message, std::string param = "",
            std::string value = "")
      : Error(message), status_(status), param_(std::move(param)),
        value_(std::move(value)) {}
  int status() const { return status_; }
  const std::string& param() const { return param_; }
  const std::string& value() const { return value_; }

 private:
  int status_;
  std::string param_, value_;
};

// A short printable form of a request value for error messages.
std::string Shown(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() >= 80) {
      out += "...";
      break;
    }
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

HttpError ParamError(const std::string& param, const std::string& value,
                     const std::string& what) {
  return HttpError(400, "parameter '" + param + "' '" + Shown(value) + "': " + what,
                   param, Shown(value));
}

std::string Dumped(const json& j) {
  return j.is_string() ? j.get<std::string>() : j.dump();
}

// The fields of one JSON object: typed, range-checked getters that remember
// which keys were read, so that an unknown key is an error too.
class Fields {
 public:
  Fields(const json& j, std::string prefix) : j_(j), prefix_(std::move(prefix)) {
    if (!j_.is_object()) {
      throw ParamError(prefix_.empty() ? "body" : prefix_, Dumped(j_),
                       "expected a JSON object");
    }
  }

  std::string Name(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  const json* Get(const std::string& key) {
    used_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end() || it->is_null()) return nullptr;
    return &*it;
  }

  std::string String(const std::string& key, const std::string& def,
                     bool required = false) {
    const json* v = Get(key);
    if (!v) {
      if (required) throw ParamError(Name(key), "", "required");
      return def;
    }
    if (!v->is_string()) throw ParamError(Name(key), v->dump(), "expected a string");
    const std::string s = v->get<std::string>();
    if (s.size() > 4096) throw ParamError(Name(key), s, "longer than 4096 bytes");
    return s;
  }

  // One of `choices`.
  std::string Choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& choices) {
    const std::string s = String(key, def);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string list;
      for (size_t i = 0; i < choices.size(); ++i) {
        list += (i ? (i + 1 == choices.size() ? " or " : ", ") : "") + choices[i];
      }
      throw ParamError(Name(key), s, "expected " + list);
    }
    return s;
  }

  int64_t Int(const std::string& key, int64_t def, int64_t lo, int64_t hi) {
    const json* v = Get(key);
    if (!v) return def;
    if (!v->is_number_integer()) {
      throw ParamError(Name(key), v->dump(), "expected an integer");
    }
    const int64_t x = v->is_number_unsigned() && v->get<uint64_t>() > INT64_MAX
                          ? INT64_MAX
                          : v->get<int64_t>();
    if (x < lo || x > hi) {
      throw ParamError(Name(key), v->dump(),
                       "must be " + std::to_string(lo) + " .. " + std::to_string(hi));
    }
    return x;
  }

  double Number(const std::string& key, double def, double lo, double hi,
                bool open_lo = false) {
    const json* v = Get(key);
    if (!v) return def;
    if (!v->is_number()) throw ParamError(Name(key), v->dump(), "expected a number");
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (open_lo && x == lo)) {
      char range[96];
      std::snprintf(range, sizeof range, "must be in %s%g, %g]", open_lo ? "(" : "[",
                    lo, hi);
      throw ParamError(Name(key), v->dump(), range);
    }
    return x;
  }

  bool Bool(const std::string& key, bool def) {
    const json* v = Get(key);
    if (!v) return def;
    if (!v->is_boolean()) throw ParamError(Name(key), v->dump(), "expected true or false");
    return v->get<bool>();
  }

  // Numbers in [lo, hi], exactly `n` of them.
  std::vector<double> Numbers(const std::string& key, size_t n, double lo,
                              double hi) {
    const json* v = Get(key);
    if (!v) return {};
    if (!v->is_array() || v->size() != n) {
      throw ParamError(Name(key), v->dump(),
                       "expected an array of " + std::to_string(n) + " numbers");
    }
    std::vector<double> out;
    for (const json& e : *v) {
      if (!e.is_number() || !std::isfinite(e.get<double>()) ||
          e.get<double>() < lo || e.get<double>() > hi) {
        char range[96];
        std::snprintf(range, sizeof range, "each value must be a number in [%g, %g]",
                      lo, hi);
        throw ParamError(Name(key), v->dump(), range);
      }
      out.push_back(e.get<double>());
    }
    return out;
  }

  void CheckNoOthers() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!used_.count(it.key())) {
        throw ParamError(Name(it.key()), Dumped(it.value()), "unknown parameter");
      }
    }
  }

 private:
  const json& j_;
  std::string prefix_;
  std::set<std::string> used_;
};

// The query parameters of a GET: only `allowed` ones, each at most once.
class Query {
 public:
  Query(const httplib::Request& req, const std::vector<std::string>& allowed)
      : req_(req) {
    for (const auto& [k, v] : req.params) {
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        throw ParamError(k, v, "unknown parameter");
      }
      if (req.get_param_value_count(k.c_str()) > 1) {
        throw ParamError(k, v, "given more than once");
      }
    }
  }
  bool Has(const std::string& k) const { return req_.has_param(k.c_str()); }
  std::string String(const std::string& k, bool required = true) const {
    if (!Has(k)) {
      if (required) throw ParamError(k, "", "required");
      return "";
    }
    const std::string v = req_.get_param_value(k.c_str());
    if (v.size() > 4096) throw ParamError(k, v, "longer than 4096 bytes");
    return v;
  }
  int64_t Int(const std::string& k, int64_t def, int64_t lo, int64_t hi) const {
    if (!Has(k)) return def;
    const std::string v = req_.get_param_value(k.c_str());
    if (v.empty() || v.size() > 18 ||
        v.find_first_not_of("0123456789") != std::string::npos) {
      throw ParamError(k, v, "expected a non-negative integer");
    }
    const int64_t x = std::stoll(v);
    if (x < lo || x > hi) {
      throw ParamError(k, v, "must be " + std::to_string(lo) + " .. " +
                                 std::to_string(hi));
    }
    return x;
  }
  bool Flag(const std::string& k) const {
    if (!Has(k)) return false;
    const std::string v = req_.get_param_value(k.c_str());
    if (v == "1" || v == "true") return true;
    if (v == "0" || v == "false") return false;
    throw ParamError(k, v, "expected 0, 1, true or false");
  }

 private:
  const httplib::Request& req_;
};

// JSON nested deeper than this is refused before it is parsed.
constexpr int kMaxJsonDepth = 32;

json ParseBody(const httplib::Request& req) {
  const std::string& b = req.body;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : b) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        throw HttpError(400, "body: JSON nested deeper than " +
                                 std::to_string(kMaxJsonDepth) + " levels",
                        "body");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    return json::parse(b);
  } catch (const json::exception& e) {
    throw HttpError(400, std::string("body: invalid JSON: ") + e.what(), "body");
  }
}

bool HasExtension(const std::string& path, const std::string& ext) {
  return path.size() > ext.size() &&
         path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}

// Checks the text of a relative path before the file system sees it.
void CheckRelativePath(const std::string& rel, const std::string& param) {
  if (rel.empty()) throw ParamError(param, rel, "empty path");
  if (rel.size() > 1024) throw ParamError(param, rel, "path longer than 1024 bytes");
  if (rel.find('\0') != std::string::npos) throw ParamError(param, rel, "NUL in path");
  if (rel.find('\\') != std::string::npos) {
    throw ParamError(param, rel, "backslash in path");
  }
  if (rel[0] == '/') {
    throw ParamError(param, rel, "absolute path; give one relative to the root");
  }
  size_t start = 0;
  for (;;) {
    const size_t end = rel.find('/', start);
    const std::string part =
        rel.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (part.empty() || part == "." || part == "..") {
      throw ParamError(param, rel, "'" + part + "' component: the path must stay "
                                   "inside the root");
    }
    for (unsigned char c : part) {
      if (c < 0x20 || c == 0x7f) throw ParamError(param, rel, "control character in path");
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

bool Inside(const fs::path& root, const fs::path& p) {
  const std::string r = root.string(), s = p.string();
  if (r == "/") return s.size() > 1 && s[0] == '/';
  return s.size() > r.size() && s.compare(0, r.size(), r) == 0 && s[r.size()] == '/';
}

fs::path CanonicalRoot(const std::string& root) {
  std::error_code ec;
  fs::path r = fs::canonical(root, ec);
  if (ec || !fs::is_directory(r, ec)) {
    throw Error("--root '" + root + "': not a folder");
  }
  return r;
}

std::string RelativeTo(const fs::path& root, const fs::path& p) {
  return p.lexically_relative(root).generic_string();
}

}  // namespace

std::string ResolveUnderRoot(const std::string& root, const std::string& rel,
                             const std::string& param) {
  CheckRelativePath(rel, param);
  const fs::path r = CanonicalRoot(root);
  std::error_code ec;
  const fs::path p = fs::canonical(r / rel, ec);
  if (ec) throw HttpError(404, "parameter '" + param + "' '" + Shown(rel) +
                                   "': no such file under the root", param, Shown(rel));
  if (!Inside(r, p)) {
    throw ParamError(param, rel, "resolves outside the root");
  }
  if (!fs::is_regular_file(p, ec)) throw ParamError(param, rel, "not a regular file");
  return p.string();
}

std::string ResolveNewUnderRoot(const std::string& root, const std::string& rel,
                                const std::string& param,
                                const std::string& extension) {
  CheckRelativePath(rel, param);
  if (!HasExtension(rel, extension)) {
    throw ParamError(param, rel, "the name must end in " + extension);
  }
  const fs::path r = CanonicalRoot(root);
  const fs::path rp(rel);
  std::error_code ec;
  const fs::path dir = fs::canonical(r / rp.parent_path(), ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw ParamError(param, rel, "its folder does not exist under the root");
  }
  if (dir != r && !Inside(r, dir)) throw ParamError(param, rel, "resolves outside the root");
  const fs::path target = dir / rp.filename();
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    throw ParamError(param, rel, "is a symbolic link; refusing to replace it");
  }
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec)) {
    throw ParamError(param, rel, "exists and is not a regular file");
  }
  return target.string();
}

namespace {

// Thrown out of an engine's progress callback to stop a cancelled job.
struct Cancelled {};

enum class JobState { kRunning, kDone, kError, kCancelled };

const char* StateName(JobState s) {
  switch (s) {
    case JobState::kRunning: return "running";
    case JobState::kDone: return "done";
    case JobState::kError: return "error";
    case JobState::kCancelled: return "cancelled";
  }
  return "?";
}

struct Job {
  int64_t id = 0;
  std::string kind;
  std::atomic<double> progress{0};
  std::atomic<bool> cancel{false};
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  std::mutex mu;  // guards everything below
  JobState state = JobState::kRunning;
  std::string stage;  // what it is doing now
  std::string message;
  json result;
  std::string png;    // the image (render) or plot (analysis)
  AccumImage accum;   // render: the accumulators when fixed point
  bool has_accum = false;
  std::thread thread;

  std::function<void(const std::string&, double)> observer;

  // For RenderParams::progress: records the fraction, stops when cancelled.
  void Step(double fraction) {
    progress = fraction;
    if (observer) observer(kind, fraction);
    if (cancel) throw Cancelled();
  }
  void CheckCancel() const {
    if (cancel) throw Cancelled();
  }
  void SetStage(const std::string& s) {
    std::lock_guard<std::mutex> l(mu);
    stage = s;
  }
};

// Everything a render request says, checked.
struct ViewRequest {
  std::string volume_rel, volume_path;
  json map_spec;  // checked by BuildMap
  std::string engine = "software", quality = "standard";
  bool maximum = false, strict = false;
  RenderParams params;
  std::string bbox_text;
  DisplayOptions display;
  bool aspect = true;
  std::string filter = "nearest";
  std::vector<double> background255;
};

}  // namespace

struct Server::Impl {
  ServerOptions opt;
  fs::path root;
  http::FrontServer front;  // the HTTP library behind vrc's own read layer
  httplib::Server& http = front;
  std::string temp_dir;
  std::atomic<int> bound_port{0};

  // Loaded volumes, most recent first.
  struct CachedVolume {
    std::string path;
    fs::file_time_type mtime;
    uintmax_t size = 0;
    std::shared_ptr<const Volume> volume;
  };
  std::mutex cache_mu;
  std::list<CachedVolume> cache;

  mutable std::mutex jobs_mu;
  std::map<int64_t, std::shared_ptr<Job>> jobs;
  int64_t next_job = 1;
  std::atomic<int64_t> temp_seq{0};

  explicit Impl(const ServerOptions& o) : opt(o), root(CanonicalRoot(o.root)) {
    if (opt.max_running_jobs < 1) opt.max_running_jobs = 1;
    if (opt.max_kept_jobs < opt.max_running_jobs) opt.max_kept_jobs = opt.max_running_jobs;
    if (opt.http_threads < 2) opt.http_threads = 2;
    if (opt.max_cached_volumes < 1) opt.max_cached_volumes = 1;
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/vrc-serve-XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw Error("vrc serve: cannot make a temporary folder " + templ);
    temp_dir = buf.data();
    Routes();
  }

  ~Impl() {
    http.stop();
    std::vector<std::shared_ptr<Job>> all;
    {
      std::lock_guard<std::mutex> l(jobs_mu);
      for (auto& [id, j] : jobs) all.push_back(j);
    }
    for (auto& j : all) j->cancel = true;
    for (auto& j : all) {
      if (j->thread.joinable()) j->thread.join();
    }
    std::error_code ec;
    fs::remove_all(temp_dir, ec);
  }

  int RunningJobs() const {
    std::lock_guard<std::mutex> l(jobs_mu);
    int n = 0;
    for (const auto& [id, j] : jobs) {
      std::lock_guard<std::mutex> jl(j->mu);
      if (j->state == JobState::kRunning) ++n;
    }
    return n;
  }

  int KeptJobs() const {
    std::lock_guard<std::mutex> l(jobs_mu);
    return static_cast<int>(jobs.size());
  }

  std::shared_ptr<const Volume> GetVolume(const std::string& path) {
    std::error_code ec;
    const auto mtime = fs::last_write_time(path, ec);
    const auto size = fs::file_size(path, ec);
    std::lock_guard<std::mutex> l(cache_mu);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (it->path == path && it->mtime == mtime && it->size == size) {
        cache.splice(cache.begin(), cache, it);
        return cache.front().volume;
      }
    }
    cache.remove_if([&](const CachedVolume& c) { return c.path == path; });
    // Drop the oldest before loading, so that at most max_cached_volumes + 1
    // are ever held (the one being loaded included).
    while (static_cast<int>(cache.size()) >= opt.max_cached_volumes) cache.pop_back();
    auto v = std::make_shared<const Volume>(LoadVolume(path));
    // A detached header may name its voxels anywhere: only inside the root.
    const std::string& data = v->provenance.data_file;
    if (!data.empty() && !Inside(root, fs::weakly_canonical(data, ec))) {
      throw ParamError("path", path, "its voxels (" + data + ") are outside the root");
    }
    cache.push_front({path, mtime, size, v});
    return v;
  }

  std::string VolumePath(const std::string& rel, const std::string& param) {
    if (!IsVolumeFileName(rel)) {
      throw ParamError(param, rel, "expected a volume (.vdt, .nrrd, .nhdr, .mha, .mhd, "
                                   ".nii, .nii.gz, .hdr, .vvd, .dat)");
    }
    return ResolveUnderRoot(root.string(), rel, param);
  }

  // A table from {"path": "x.vmt"} or {"preset": "gray"}, with "edits":
  // {"a": [[value, level], ...], ...} replacing whole component curves.
  MapTable BuildMap(const json& spec, int bits, const std::string& volume_rel) {
    Fields f(spec, "map");
    const std::string path = f.String("path", "");
    const std::string preset = f.String("preset", "");
    MapTable m;
    if (!path.empty() && !preset.empty()) {
      throw ParamError("map", spec.dump(), "give either path or preset, not both");
    }
    if (!path.empty()) {
      if (!HasExtension(path, ".vmt")) throw ParamError("map.path", path, "expected a .vmt map");
      m = LoadVmt(ResolveUnderRoot(root.string(), path, "map.path"));
      m.CheckFits(bits, path, volume_rel);
    } else if (!preset.empty()) {
      const auto names = PresetNames();
      if (std::find(names.begin(), names.end(), preset) == names.end()) {
        throw ParamError("map.preset", preset, "unknown preset");
      }
      // "window": [LO, HI] lays the preset over that window of the values
      // (the viewer's map fitted to the volume on open).
      const std::vector<double> win = f.Numbers("window", 2, 0, 65535);
      if (win.empty()) {
        m = PresetMap(preset, bits);
      } else {
        Window w;
        w.lo = static_cast<uint32_t>(win[0]);
        w.hi = static_cast<uint32_t>(win[1]);
        if (!(w.lo < w.hi) || w.hi > (1u << bits) - 1 || win[0] != w.lo || win[1] != w.hi) {
          throw ParamError("map.window", spec["window"].dump(),
                           "expected whole numbers LO < HI within the " +
                               std::to_string(bits) + "-bit values");
        }
        m = WindowedPreset(preset, bits, w);
      }
    } else {
      throw ParamError("map", spec.dump(), "needs path or preset");
    }
    if (const json* e = f.Get("edits")) {
      Fields ef(*e, "map.edits");
      for (MapComponent c : {MapComponent::kR, MapComponent::kG, MapComponent::kB,
                             MapComponent::kA}) {
        const std::string name = ComponentName(c);
        const json* pts = ef.Get(name);
        if (!pts) continue;
        SetCurve(m, c, ParsePoints(*pts, c, bits, "map.edits." + name));
      }
      ef.CheckNoOthers();
    }
    f.CheckNoOthers();
    m.Check("map");
    return m;
  }

  static std::vector<ControlPoint> ParsePoints(const json& pts, MapComponent c, int bits,
                                               const std::string& param) {
    if (!pts.is_array() || pts.empty() || pts.size() > 4096) {
      throw ParamError(param, pts.dump(), "expected 1 .. 4096 points [value, level]");
    }
    const int64_t vmax = (int64_t{1} << bits) - 1;
    const int64_t lmax = ComponentMax(c);
    std::vector<ControlPoint> out;
    for (size_t i = 0; i < pts.size(); ++i) {
      const json& p = pts[i];
      const std::string pname = param + "[" + std::to_string(i) + "]";
      if (!p.is_array() || p.size() != 2 || !p[0].is_number_integer() ||
          !p[1].is_number_integer()) {
        throw ParamError(pname, p.dump(), "expected [value, level] integers");
      }
      const int64_t v = p[0].get<int64_t>(), l = p[1].get<int64_t>();
      if (v < 0 || v > vmax) {
        throw ParamError(pname, p.dump(), "value must be 0 .. " + std::to_string(vmax));
      }
      if (l < 0 || l > lmax) {
        throw ParamError(pname, p.dump(), "level must be 0 .. " + std::to_string(lmax));
      }
      if (!out.empty() && v <= int64_t{out.back().value}) {
        throw ParamError(pname, p.dump(), "values must be strictly increasing");
      }
      out.push_back({static_cast<uint32_t>(v), static_cast<uint32_t>(l)});
    }
    return out;
  }

  ViewRequest ParseView(const json& body, Fields& f) {
    ViewRequest v;
    v.volume_rel = f.String("volume", "", true);
    v.volume_path = VolumePath(v.volume_rel, "volume");
    const json* map = f.Get("map");
    if (!map) throw ParamError("map", "", "required");
    v.map_spec = *map;
    v.engine = f.Choice("engine", "software", {"software", "rtl"});
    const int64_t bits = f.Int("bits", 0, kMinBits, kMaxBits);
    v.quality = f.Choice("quality", bits ? "custom" : "standard",
                         {"standard", "maximum", "custom"});
    if (v.quality == "standard") {
      if (bits && bits != kStandardBits) {
        throw ParamError("bits", std::to_string(bits),
                         "quality standard is 12 bits; use quality custom");
      }
      v.params.datapath.bits = kStandardBits;
    } else if (v.quality == "custom") {
      if (!bits) throw ParamError("bits", "", "quality custom needs bits 8 .. 16");
      v.params.datapath.bits = static_cast<int>(bits);
    } else {
      if (bits) {
        throw ParamError("bits", std::to_string(bits),
                         "quality maximum is double precision, it has no bits");
      }
      v.maximum = true;
    }
    if (v.maximum && v.engine == "rtl") {
      throw ParamError("engine", "rtl", "quality maximum is double precision and has no "
                                        "rtl engine");
    }
    v.params.datapath.rounding =
        ParseRounding(f.Choice("rounding", "trunc", {"trunc", "nearest"}), "rounding");
    v.params.dir = ParseDirection(
        f.Choice("dir", "+z", {"+x", "-x", "+y", "-y", "+z", "-z"}), "dir");
    v.params.skip = f.Bool("skip", true);
    v.strict = f.Bool("strict", false);
    v.bbox_text = f.String("bbox", "");
    v.display.finish = ParseFinish(f.Choice("finish", "over", {"over", "paper"}), "finish");
    v.filter = f.Choice("filter", "nearest", {"nearest", "bilinear"});
    v.display.bilinear = v.filter == "bilinear";
    v.display.scale = f.Number("scale", 1, 0, 16, true);
    v.aspect = f.Bool("aspect", true);  // spacing-true pictures (--no-aspect: false)
    v.background255 = f.Numbers("background", 3, 0, 255);
    for (size_t c = 0; c < v.background255.size(); ++c) {
      v.display.background[c] = v.background255[c] / 255.0;
    }
    const std::vector<double> center = f.Numbers("center", 2, -1e6, 1e6);
    if (!center.empty()) {
      v.display.has_center = true;
      v.display.center_x = center[0];
      v.display.center_y = center[1];
    }
    (void)body;
    return v;
  }

  // Checks what needs the volume (bbox, output size) before any work starts.
  void CheckViewAgainst(ViewRequest& v, const Volume& vol) {
    if (!v.bbox_text.empty()) v.params.bbox = ParseBBox(v.bbox_text, vol, "bbox");
    const BBox box = v.params.bbox.empty() ? BBox::Whole(vol) : v.params.bbox;
    const RayGeometry g(vol, v.params.dir, box);
    const double out_px = std::ceil(g.width * v.display.scale * v.display.stretch_x) *
                          std::ceil(g.height * v.display.scale * v.display.stretch_y);
    if (out_px > 16.0 * 1024 * 1024) {
      throw ParamError("scale", std::to_string(v.display.scale),
                       "the image would be above 16 Mpixel");
    }
  }

  // The `vrc render` options that give the same image (after VOL --map MAP).
  static json CliArgs(const ViewRequest& v, const std::string& engine) {
    json a = json::array();
    a.push_back("--engine");
    a.push_back(engine == "maximum" ? "software" : engine);
    a.push_back("--quality");
    a.push_back(v.quality);
    if (v.quality == "custom") {
      a.push_back("--bits");
      a.push_back(std::to_string(v.params.datapath.bits));
    }
    if (!v.maximum) {
      a.push_back("--rounding");
      a.push_back(RoundingName(v.params.datapath.rounding));
    }
    a.push_back("--dir");
    a.push_back(v.params.dir.Name());
    if (!v.bbox_text.empty()) {
      a.push_back("--bbox");
      a.push_back(v.bbox_text);
    }
    if (!v.params.skip) a.push_back("--no-skip");
    if (!v.aspect) a.push_back("--no-aspect");
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.17g", v.display.scale);
    a.push_back("--scale");
    a.push_back(buf);
    a.push_back("--filter");
    a.push_back(v.filter);
    a.push_back("--finish");
    a.push_back(v.display.finish == Finish::kPaper ? "paper" : "over");
    if (!v.background255.empty()) {
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v.background255[0],
                    v.background255[1], v.background255[2]);
      a.push_back("--background");
      a.push_back(buf);
    }
    if (v.display.has_center) {
      std::snprintf(buf, sizeof buf, "%.17g,%.17g", v.display.center_x,
                    v.display.center_y);
      a.push_back("--center");
      a.push_back(buf);
    }
    return a;
  }

  std::string EncodePng(const RgbImage& img) {
    const std::string path =
        temp_dir + "/img-" + std::to_string(temp_seq.fetch_add(1)) + ".png";
    WriteImage(img, path);
    std::string bytes = ReadFile(path, size_t{1} << 30);
    std::error_code ec;
    fs::remove(path, ec);
    return bytes;
  }

  std::shared_ptr<Job> StartJob(const std::string& kind,
                                std::function<void(Job&)> work) {
    auto job = std::make_shared<Job>();
    job->kind = kind;
    job->observer = opt.progress_observer;
    std::lock_guard<std::mutex> l(jobs_mu);
    int running = 0;
    for (const auto& [id, j] : jobs) {
      std::lock_guard<std::mutex> jl(j->mu);
      if (j->state == JobState::kRunning) ++running;
    }
    if (running >= opt.max_running_jobs) {
      throw HttpError(429, "too many jobs running (" + std::to_string(running) +
                               "): wait for one to finish or cancel it");
    }
    // Forget the oldest finished jobs beyond the limit.
    while (static_cast<int>(jobs.size()) >= opt.max_kept_jobs) {
      auto victim = jobs.end();
      for (auto it = jobs.begin(); it != jobs.end(); ++it) {
        std::lock_guard<std::mutex> jl(it->second->mu);
        if (it->second->state != JobState::kRunning) {
          victim = it;
          break;
        }
      }
      if (victim == jobs.end()) break;
      if (victim->second->thread.joinable()) victim->second->thread.join();
      jobs.erase(victim);
    }
    job->id = next_job++;
    jobs[job->id] = job;
    Job* raw = job.get();
    job->thread = std::thread([raw, work = std::move(work)]() {
      JobState end = JobState::kDone;
      std::string message;
      try {
        work(*raw);
      } catch (const Cancelled&) {
        end = JobState::kCancelled;
        message = "cancelled";
      } catch (const std::bad_alloc&) {
        end = JobState::kError;
        message = "out of memory";
      } catch (const std::exception& e) {
        end = JobState::kError;
        message = e.what();
      } catch (...) {
        end = JobState::kError;
        message = "unknown failure";
      }
      std::lock_guard<std::mutex> jl(raw->mu);
      if (end == JobState::kDone) raw->progress = 1;
      raw->state = end;
      raw->message = message;
      raw->stage.clear();
    });
    return job;
  }

  std::shared_ptr<Job> FindJob(const Query& q) {
    const int64_t id = q.Int("id", -1, 1, INT64_MAX / 2);
    if (id < 0) throw ParamError("id", "", "required");
    std::lock_guard<std::mutex> l(jobs_mu);
    auto it = jobs.find(id);
    if (it == jobs.end()) {
      throw HttpError(404, "parameter 'id' '" + std::to_string(id) + "': no such job",
                      "id", std::to_string(id));
    }
    return it->second;
  }

  std::unique_ptr<Renderer> Engine(const ViewRequest& v, std::string& notice) {
    if (v.maximum) return MakeMaximumRenderer();
    if (v.engine == "rtl") {
      if (RtlWidthAvailable(v.params.datapath.bits)) return MakeRtlRenderer();
      if (v.strict) {
        throw ParamError("engine", "rtl", "no RTL model is built for bits " +
                                              std::to_string(v.params.datapath.bits));
      }
      notice = "no RTL model for " + std::to_string(v.params.datapath.bits) +
               " bits; rendered in software";
    }
    return MakeSoftwareRenderer();
  }

  static json StatsJson(const RenderResult& r) {
    json j;
    j["engine"] = r.engine;
    j["samples_total"] = r.stats.samples_total;
    j["samples_visited"] = r.stats.samples_visited;
    j["seconds"] = r.stats.seconds;
    j["samples_per_second"] =
        r.stats.seconds > 0 ? r.stats.samples_visited / r.stats.seconds : 0.0;
    if (r.engine == "rtl") {
      j["bus_writes"] = r.stats.bus_writes;
      j["bus_reads"] = r.stats.bus_reads;
      j["cycles"] = r.stats.cycles;
      j["modeled_seconds"] = r.stats.modeled_seconds;
    }
    return j;
  }

  // Parses a view request and loads what it needs, failing before any job.
  struct PreparedView {
    ViewRequest view;
    std::shared_ptr<const Volume> volume;
    std::shared_ptr<const MapTable> map;
  };
  PreparedView Prepare(const json& body, Fields& f) {
    PreparedView p;
    p.view = ParseView(body, f);
    f.CheckNoOthers();
    p.volume = GetVolume(p.view.volume_path);
    p.map = std::make_shared<const MapTable>(
        BuildMap(p.view.map_spec, p.volume->bits(), p.view.volume_rel));
    if (p.view.aspect) {
      SpacingStretch(*p.volume, p.view.params.dir, &p.view.display.stretch_x,
                     &p.view.display.stretch_y);
    }
    CheckViewAgainst(p.view, *p.volume);
    p.view.params.threads = opt.render_threads;
    p.view.params = Validate(*p.volume, *p.map, p.view.params);
    return p;
  }

  void RenderJob(Job& job, const PreparedView& pv) {
    const ViewRequest& v = pv.view;
    std::string notice;
    auto engine = Engine(v, notice);
    RenderParams p = v.params;
    // The rtl engine catches in every worker and joins before it rethrows,
    // so a cancel may throw out of any number of its threads.
    if (engine->name() == "rtl") p.threads = 0;
    p.progress = [&job](double f) { job.Step(f * 0.95); };
    job.SetStage("render " + engine->name());
    RenderResult r = engine->Render(*pv.volume, *pv.map, p);
    job.CheckCancel();
    job.SetStage("image");
    const RgbImage img = Display(r, v.display);
    std::string png = EncodePng(img);
    json res = StatsJson(r);
    res["quality"] = v.quality;
    res["bits"] = v.maximum ? json(nullptr) : json(v.params.datapath.bits);
    res["rounding"] = v.maximum ? json(nullptr)
                                : json(RoundingName(v.params.datapath.rounding));
    res["dir"] = v.params.dir.Name();
    res["bbox"] = BBoxString(v.params.bbox);
    res["width"] = r.fixed_point ? r.accum.width : r.real.width;
    res["height"] = r.fixed_point ? r.accum.height : r.real.height;
    res["image_width"] = img.width;
    res["image_height"] = img.height;
    res["fixed_point"] = r.fixed_point;
    res["volume"] = v.volume_rel;
    res["cli"] = CliArgs(v, r.engine);
    if (!notice.empty()) res["notice"] = notice;
    std::lock_guard<std::mutex> l(job.mu);
    job.result = std::move(res);
    job.png = std::move(png);
    if (r.fixed_point) {
      job.accum = std::move(r.accum);
      job.has_accum = true;
    }
  }

  // The badge: RTL and software accumulators of the same view, compared.
  void CompareJob(Job& job, const PreparedView& pv) {
    const ViewRequest& v = pv.view;
    json res;
    res["bits"] = v.params.datapath.bits;
    if (v.maximum) {
      res["available"] = false;
      res["message"] = "quality maximum has no fixed-point accumulators to compare";
    } else if (!RtlWidthAvailable(v.params.datapath.bits)) {
      res["available"] = false;
      res["message"] = "no RTL model is built for " +
                       std::to_string(v.params.datapath.bits) + " bits";
    } else {
      RenderParams p = v.params;
      p.progress = [&job](double f) { job.Step(f * 0.2); };
      job.SetStage("render software");
      const RenderResult sw = MakeSoftwareRenderer()->Render(*pv.volume, *pv.map, p);
      job.CheckCancel();
      p.progress = [&job](double f) { job.Step(0.2 + f * 0.8); };
      job.SetStage("render rtl");
      p.threads = 0;
      const RenderResult hw = MakeRtlRenderer()->Render(*pv.volume, *pv.map, p);
      job.CheckCancel();
      uint64_t differing = 0;
      json first = nullptr;
      const uint64_t pixels = uint64_t{sw.accum.width} * sw.accum.height;
      const bool same_size =
          sw.accum.width == hw.accum.width && sw.accum.height == hw.accum.height;
      if (same_size) {
        for (uint32_t y = 0; y < sw.accum.height; ++y) {
          for (uint32_t x = 0; x < sw.accum.width; ++x) {
            const Accum a = sw.accum.at(x, y), b = hw.accum.at(x, y);
            if (a == b) continue;
            if (!differing) {
              first = {{"x", x}, {"y", y},
                       {"software", {a.r, a.g, a.b, a.a}},
                       {"rtl", {b.r, b.g, b.b, b.a}}};
            }
            ++differing;
          }
        }
      }
      res["available"] = true;
      res["equal"] = same_size && differing == 0;
      res["pixels"] = pixels;
      res["differing"] = same_size ? differing : pixels;
      res["first_difference"] = first;
      res["software"] = StatsJson(sw);
      res["rtl"] = StatsJson(hw);
    }
    std::lock_guard<std::mutex> l(job.mu);
    job.result = std::move(res);
  }

  // The render analysis (host/analysis/analysis.h): every fixed-point width and
  // rounding against double precision for the current view, and its plot.
  void AnalysisJob(Job& job, const PreparedView& pv, int bits_lo, int bits_hi) {
    const ViewRequest& v = pv.view;
    AnalysisOptions o;
    o.dir = v.params.dir;
    o.bbox = v.params.bbox;
    o.display = v.display;
    o.display.scale = 1;  // the figures are of the render's own pixels
    o.display.has_center = false;
    o.threads = 0;  // progress comes between renders: throwing there is safe
    o.min_bits = bits_lo;
    o.max_bits = bits_hi;
    o.progress = [&job](double f) { job.Step(f * 0.95); };
    job.SetStage("analysis: " + std::to_string(2 * (bits_hi - bits_lo + 1) + 1) + " renders");
    const std::vector<AnalysisRow> rows = Analyze(*pv.volume, *pv.map, o);
    job.CheckCancel();
    job.SetStage("plot");
    const std::string path =
        temp_dir + "/plot-" + std::to_string(temp_seq.fetch_add(1)) + ".png";
    PlotAnalysis(rows, "render analysis: " + v.volume_rel + ", " + o.dir.Name(), path);
    std::string png = ReadFile(path, size_t{1} << 28);
    std::error_code ec;
    fs::remove(path, ec);
    json res = AnalysisJson(rows);
    res["dir"] = o.dir.Name();
    res["volume"] = v.volume_rel;
    std::lock_guard<std::mutex> l(job.mu);
    job.result = std::move(res);
    job.png = std::move(png);
  }

  static void SendJson(httplib::Response& res, const json& j, int status = 200) {
    res.status = status;
    // Messages quote request bytes, which need not be UTF-8.
    res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace),
                    "application/json");
  }

  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  static Handler Wrap(Handler h) {
    return [h](const httplib::Request& req, httplib::Response& res) {
      try {
        h(req, res);
      } catch (const HttpError& e) {
        json j = {{"error", e.what()}};
        if (!e.param().empty()) j["param"] = e.param();
        if (!e.value().empty()) j["value"] = e.value();
        SendJson(res, j, e.status());
      } catch (const Error& e) {
        SendJson(res, {{"error", e.what()}}, 400);
      } catch (const std::bad_alloc&) {
        SendJson(res, {{"error", "out of memory"}}, 503);
      } catch (const std::exception& e) {
        SendJson(res, {{"error", std::string("internal error: ") + e.what()}}, 500);
      }
    };
  }

  json MapJson(const MapTable& m, const std::vector<std::vector<ControlPoint>>& points) {
    json j;
    j["bits"] = m.bits();
    j["size"] = m.size();
    const uint32_t samples = std::min<uint32_t>(m.size(), 1024);
    json values = json::array();
    for (uint32_t i = 0; i < samples; ++i) {
      values.push_back(static_cast<uint32_t>(uint64_t{i} * (m.size() - 1) /
                                             std::max<uint32_t>(samples - 1, 1)));
    }
    j["values"] = values;
    int ci = 0;
    for (MapComponent c : {MapComponent::kR, MapComponent::kG, MapComponent::kB,
                           MapComponent::kA}) {
      json curve = json::array();
      for (const json& v : values) curve.push_back(GetComponent(m.entry(v.get<uint32_t>()), c));
      j["curves"][ComponentName(c)] = curve;
      json pts = json::array();
      for (const ControlPoint& p : points[ci]) pts.push_back({p.value, p.level});
      j["points"][ComponentName(c)] = pts;
      // Whether the points give the table's curve exactly.
      const auto rebuilt = InterpolateCurve(points[ci], m.size());
      bool exact = true;
      for (uint32_t v = 0; v < m.size() && exact; ++v) {
        exact = rebuilt[v] == GetComponent(m.entry(v), c);
      }
      j["exact"][ComponentName(c)] = exact;
      j["max"][ComponentName(c)] = ComponentMax(c);
      ++ci;
    }
    return j;
  }

  // Control points that give a component's curve: its corners, found by
  // growing each linear piece as long as InterpolateCurve reproduces it,
  // within a tolerance of `tol` levels; at most 64 points.
  // Values of y that the curve through `pts` misses on [pts[i0], pts[i1]].
  static uint64_t Misses(const std::vector<ControlPoint>& pts, size_t i0, size_t i1,
                         const std::vector<uint32_t>& y) {
    uint64_t miss = 0;
    for (size_t i = i0; i < i1; ++i) {
      const uint32_t a = pts[i].value, b = pts[i + 1].value;
      const int64_t den = b - a;
      for (uint32_t v = a; v <= b; ++v) {
        const int64_t num = int64_t{pts[i].level} * (b - v) + int64_t{pts[i + 1].level} * (v - a);
        miss += (2 * num + den) / (2 * den) != int64_t{y[v]};
      }
    }
    return miss;
  }

  // Moves each inner point a little (value +-8, level +-1) where that makes
  // its two pieces miss fewer values: rounding lets a piece run a value or
  // two past the true corner, and only the true corner gives the curve
  // exactly.
  static std::vector<ControlPoint> Refine(std::vector<ControlPoint> pts,
                                          const std::vector<uint32_t>& y, int64_t max) {
    for (int pass = 0; pass < 2; ++pass) {
      for (size_t i = 1; i + 1 < pts.size(); ++i) {
        ControlPoint best = pts[i];
        uint64_t best_miss = Misses(pts, i - 1, i + 1, y);
        const int64_t lo = std::max<int64_t>(pts[i - 1].value + 1, int64_t{pts[i].value} - 8);
        const int64_t hi = std::min<int64_t>(pts[i + 1].value - 1, int64_t{pts[i].value} + 8);
        for (int64_t v = lo; v <= hi && best_miss; ++v) {
          for (int dl = -1; dl <= 1 && best_miss; ++dl) {
            const int64_t l = int64_t{y[v]} + dl;
            if (l < 0 || l > max) continue;
            std::vector<ControlPoint> trial = pts;
            trial[i] = {static_cast<uint32_t>(v), static_cast<uint32_t>(l)};
            const uint64_t miss = Misses(trial, i - 1, i + 1, y);
            if (miss < best_miss) {
              best = trial[i];
              best_miss = miss;
            }
          }
        }
        pts[i] = best;
      }
    }
    return pts;
  }

  static std::vector<ControlPoint> CurvePoints(const MapTable& m, MapComponent c) {
    const uint32_t n = m.size();
    std::vector<uint32_t> y(n);
    for (uint32_t v = 0; v < n; ++v) y[v] = GetComponent(m.entry(v), c);
    for (uint32_t tol : {0u, 1u, 2u, 4u, 8u, 16u}) {
      // Whether the line from (a, y[a]) to (b, y[b]), rounded as
      // InterpolateCurve rounds, stays within tol of the curve.
      auto fits = [&](uint32_t a, uint32_t b) {
        const int64_t den = b - a;
        for (uint32_t v = a; v <= b; ++v) {
          const int64_t num = int64_t{y[a]} * (b - v) + int64_t{y[b]} * (v - a);
          const int64_t lin = (2 * num + den) / (2 * den);
          if (std::llabs(lin - int64_t{y[v]}) > tol) return false;
        }
        return true;
      };
      // The farthest end of a piece from a (galloping, then bisecting).
      auto reach = [&](uint32_t a) {
        uint32_t b = a + 1, step = 1;
        while (b + step <= n - 1 && fits(a, b + step)) {
          b += step;
          step *= 2;
        }
        while (step > 1) {
          step /= 2;
          if (b + step <= n - 1 && fits(a, b + step)) b += step;
        }
        return b;
      };
      std::vector<ControlPoint> pts{{0, y[0]}};
      uint32_t a = 0;
      bool ok = true;
      while (a < n - 1) {
        // The farthest end is not always the corner (rounding lets a flat
        // piece run a value or two past it): of the ends near it, take the
        // one from which the next piece reaches farthest.
        const uint32_t far = reach(a);
        uint32_t best = far, best_next = far == n - 1 ? far : reach(far);
        for (uint32_t c = far; far < n - 1 && c > a + 1 && c + 8 > far;) {
          --c;
          const uint32_t next = reach(c);
          if (next > best_next) {
            best = c;
            best_next = next;
          }
        }
        pts.push_back({best, y[best]});
        a = best;
        if (pts.size() > 64) {
          ok = false;
          break;
        }
      }
      if (ok) return Refine(pts, y, ComponentMax(c));
    }
    // A curve too wiggly for 64 points: sample it evenly.
    std::vector<ControlPoint> pts;
    for (uint32_t i = 0; i < 33; ++i) {
      const uint32_t v = static_cast<uint32_t>(uint64_t{i} * (n - 1) / 32);
      pts.push_back({v, y[v]});
    }
    return pts;
  }

  json FilesJson() {
    json vols = json::array(), maps = json::array();
    std::error_code ec;
    int listed = 0;
    bool truncated = false;
    fs::recursive_directory_iterator it(
        root, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it.depth() > 8) {
        it.disable_recursion_pending();
        continue;
      }
      const fs::path& p = it->path();
      const std::string name = p.filename().string();
      if (!name.empty() && name[0] == '.') {
        if (it->is_directory(ec)) it.disable_recursion_pending();
        continue;
      }
      const bool vdt = IsVolumeFileName(name), vmt = HasExtension(name, ".vmt");
      if (!vdt && !vmt) continue;
      // A symlink counts only when it resolves to a file inside the root.
      const fs::path canon = fs::canonical(p, ec);
      if (ec || !Inside(root, canon) || !fs::is_regular_file(canon, ec)) {
        ec.clear();
        continue;
      }
      if (++listed > opt.max_listed_files) {
        truncated = true;
        break;
      }
      json e = {{"path", RelativeTo(root, p)}, {"bytes", fs::file_size(canon, ec)}};
      (vdt ? vols : maps).push_back(e);
    }
    auto by_path = [](const json& a, const json& b) { return a["path"] < b["path"]; };
    std::sort(vols.begin(), vols.end(), by_path);
    std::sort(maps.begin(), maps.end(), by_path);
    return {{"volumes", vols}, {"maps", maps}, {"truncated", truncated}};
  }

  void Routes() {
    http.set_payload_max_length(opt.max_body_bytes);
    // Connections, deadlines and workers are http_front.cc's (issue 14).
    if (!opt.quiet) {
      http.set_logger([](const httplib::Request& req, const httplib::Response& res) {
        std::fprintf(stderr, "vrc serve: %s %s %d\n", Shown(req.method).c_str(),
                     Shown(req.path).c_str(), res.status);
      });
    }
    // Host, token and unknown methods are checked before this (http_front.cc).
    http.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
      const std::string want = http::RouteMethod(req.path);
      if (!want.empty() && req.method != want && !(want == "GET" && req.method == "HEAD")) {
        res.set_header("Allow", want);
        SendJson(res, {{"error", "method " + Shown(req.method) + " not allowed on " +
                                     req.path + "; use " + want}},
                 405);
        return httplib::Server::HandlerResponse::Handled;
      }
      // A form on another site cannot send this type without a preflight.
      if (req.method == "POST" && req.get_header_value("Content-Type") != "application/json") {
        SendJson(res, {{"error", "POST bodies must be sent as Content-Type "
                                 "application/json, not '" +
                                     Shown(req.get_header_value("Content-Type")) + "'"}},
                 415);
        return httplib::Server::HandlerResponse::Handled;
      }
      res.set_header("X-Content-Type-Options", "nosniff");
      res.set_header("Cache-Control", "no-store");
      res.set_header("Content-Security-Policy",
                     "default-src 'self'; img-src 'self' blob: data:; "
                     "style-src 'self'; script-src 'self'; frame-ancestors 'none'");
      return httplib::Server::HandlerResponse::Unhandled;
    });
    http.set_error_handler(httplib::Server::HandlerWithResponse(
        [](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      std::string what = res.status == 404   ? "no such page: " + Shown(req.path)
                         : res.status == 413 ? "request body too large"
                         : res.status == 405 ? "method not allowed"
                                             : "bad request";
      SendJson(res, {{"error", what}}, res.status);
      return httplib::Server::HandlerResponse::Handled;
    }));
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
          SendJson(res, {{"error", "internal error"}}, 500);
        });

    auto asset = [this](const char* path, const char* type, const char* data,
                        size_t size) {
      http.Get(path, [type, data, size](const httplib::Request&, httplib::Response& res) {
        res.set_content(data, size, type);
      });
    };
    asset("/", "text/html; charset=utf-8", kWebIndexHtml, sizeof kWebIndexHtml - 1);
    asset("/index.html", "text/html; charset=utf-8", kWebIndexHtml,
          sizeof kWebIndexHtml - 1);
    asset("/app.js", "text/javascript; charset=utf-8", kWebAppJs, sizeof kWebAppJs - 1);
    asset("/style.css", "text/css; charset=utf-8", kWebStyleCss, sizeof kWebStyleCss - 1);

    http.Get("/api/info", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {});
      json widths = json::array();
      for (int b : RtlWidths()) widths.push_back(b);
      SendJson(res, {{"name", "vrc serve"},
                     {"root", root.filename().string()},
                     {"engines", {"software", "rtl"}},
                     {"qualities", {"standard", "maximum", "custom"}},
                     {"rtl_widths", widths},
                     {"presets", PresetNames()},
                     {"max_body_bytes", opt.max_body_bytes},
                     {"max_running_jobs", opt.max_running_jobs},
                     {"running_jobs", RunningJobs()},
                     {"kept_jobs", KeptJobs()}});
    }));

    http.Get("/api/files", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {});
      SendJson(res, FilesJson());
    }));

    http.Get("/api/volume", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {"path"});
      const std::string rel = q.String("path");
      const auto vol = GetVolume(VolumePath(rel, "path"));
      const VolumeStats s = ComputeStats(*vol);
      SendJson(res, {{"path", rel},
                     {"dims", {vol->nx(), vol->ny(), vol->nz()}},
                     {"bits", vol->bits()},
                     {"spacing", {vol->spacing[0], vol->spacing[1], vol->spacing[2]}},
                     {"min", s.min},
                     {"max", s.max},
                     {"mean", s.mean},
                     {"source_type", vol->provenance.source_type},
                     {"offset", vol->provenance.offset},
                     {"rescaled", vol->provenance.rescaled},
                     {"fit", VolumeFitJson(*vol)}});
    }));

    http.Get("/api/histogram",
             Wrap([this](const httplib::Request& req, httplib::Response& res) {
               Query q(req, {"path", "bins"});
               const std::string rel = q.String("path");
               const int64_t bins = q.Int("bins", 256, 1, 65536);
               const auto vol = GetVolume(VolumePath(rel, "path"));
               const Histogram h =
                   ComputeHistogram(*vol, static_cast<uint32_t>(bins), "bins");
               json b = json::array();
               for (const HistogramBin& x : h.bins) b.push_back({x.lo, x.hi, x.count});
               SendJson(res, {{"path", rel}, {"bits", h.bits}, {"min", h.min},
                              {"max", h.max}, {"total", h.total}, {"bins", b}});
             }));

    // A map for the editor: sampled curves and control points of each
    // component, from a file, a preset, or a file/preset with edits.
    http.Post("/api/map", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      const int64_t bits = f.Int("bits", 0, kMinBits, kMaxBits);
      if (!bits) throw ParamError("bits", "", "required: the volume's bits 8 .. 16");
      const json* spec = f.Get("map");
      if (!spec) throw ParamError("map", "", "required");
      f.CheckNoOthers();
      const MapTable m = BuildMap(*spec, static_cast<int>(bits), "the volume");
      std::vector<std::vector<ControlPoint>> pts;
      const std::string preset = spec->is_object() && spec->contains("preset") &&
                                         (*spec)["preset"].is_string() &&
                                         !spec->contains("edits")
                                     ? (*spec)["preset"].get<std::string>()
                                     : "";
      for (MapComponent c : {MapComponent::kR, MapComponent::kG, MapComponent::kB,
                             MapComponent::kA}) {
        pts.push_back(preset.empty() ? CurvePoints(m, c)
                                     : PresetCurve(preset, c, static_cast<int>(bits)));
      }
      SendJson(res, MapJson(m, pts));
    }));

    http.Post("/api/map/save",
              Wrap([this](const httplib::Request& req, httplib::Response& res) {
                const json body = ParseBody(req);
                Fields f(body, "");
                const std::string rel = f.String("path", "", true);
                const int64_t bits = f.Int("bits", 0, kMinBits, kMaxBits);
                if (!bits) throw ParamError("bits", "", "required: the map's bits 8 .. 16");
                const json* spec = f.Get("map");
                if (!spec) throw ParamError("map", "", "required");
                const bool overwrite = f.Bool("overwrite", false);
                f.CheckNoOthers();
                const std::string target = ResolveNewUnderRoot(root.string(), rel, "path", ".vmt");
                std::error_code ec;
                if (fs::exists(target, ec) && !overwrite) {
                  throw ParamError("path", rel, "exists; set overwrite to replace it");
                }
                const MapTable m = BuildMap(*spec, static_cast<int>(bits), "the volume");
                SaveVmt(m, target);
                SendJson(res, {{"path", rel}, {"bits", bits}});
              }));

    http.Post("/api/render", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      auto pv = std::make_shared<PreparedView>(Prepare(body, f));
      auto job = StartJob("render", [this, pv](Job& j) { RenderJob(j, *pv); });
      SendJson(res, {{"job", job->id}}, 202);
    }));

    http.Post("/api/compare", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      auto pv = std::make_shared<PreparedView>(Prepare(body, f));
      auto job = StartJob("compare", [this, pv](Job& j) { CompareJob(j, *pv); });
      SendJson(res, {{"job", job->id}}, 202);
    }));

    http.Post("/api/analysis",
              Wrap([this](const httplib::Request& req, httplib::Response& res) {
                json body = ParseBody(req);
                if (!body.is_object()) throw ParamError("body", Dumped(body), "expected a JSON object");
                // The analysis's own range; the rest is a view.
                json view = body;
                int64_t lo = kMinBits, hi = kMaxBits;
                if (view.contains("bits_from")) {
                  const json one = {{"bits_from", view["bits_from"]}};
                  Fields af(one, "");
                  lo = af.Int("bits_from", kMinBits, kMinBits, kMaxBits);
                  view.erase("bits_from");
                }
                if (view.contains("bits_to")) {
                  const json one = {{"bits_to", view["bits_to"]}};
                  Fields af(one, "");
                  hi = af.Int("bits_to", kMaxBits, kMinBits, kMaxBits);
                  view.erase("bits_to");
                }
                if (lo > hi) {
                  throw ParamError("bits_from", std::to_string(lo),
                                   "above bits_to " + std::to_string(hi));
                }
                Fields f(view, "");
                auto pv = std::make_shared<PreparedView>(Prepare(view, f));
                auto job = StartJob("analysis", [this, pv, lo, hi](Job& j) {
                  AnalysisJob(j, *pv, static_cast<int>(lo), static_cast<int>(hi));
                });
                SendJson(res, {{"job", job->id}}, 202);
              }));

    http.Get("/api/job", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {"id"});
      auto job = FindJob(q);
      std::lock_guard<std::mutex> l(job->mu);
      json j = {{"id", job->id},
                {"kind", job->kind},
                {"state", StateName(job->state)},
                {"progress", job->progress.load()},
                {"stage", job->stage},
                {"elapsed", std::chrono::duration<double>(
                                std::chrono::steady_clock::now() - job->started)
                                .count()}};
      if (!job->message.empty()) j["message"] = job->message;
      if (job->state == JobState::kDone) {
        j["result"] = job->result;
        j["has_image"] = !job->png.empty();
        j["has_accum"] = job->has_accum;
      }
      SendJson(res, j);
    }));

    auto done_job = [this](const Query& q) {
      auto job = FindJob(q);
      std::unique_lock<std::mutex> l(job->mu);
      if (job->state != JobState::kDone) {
        throw HttpError(409, "job " + std::to_string(job->id) + " is " +
                                 StateName(job->state) + ", not done",
                        "id", std::to_string(job->id));
      }
      return job;
    };

    http.Get("/api/job/image",
             Wrap([done_job](const httplib::Request& req, httplib::Response& res) {
               Query q(req, {"id"});
               auto job = done_job(q);
               std::lock_guard<std::mutex> l(job->mu);
               if (job->png.empty()) {
                 throw HttpError(404, "job " + std::to_string(job->id) + " has no image",
                                 "id", std::to_string(job->id));
               }
               res.set_content(job->png, "image/png");
             }));

    http.Get("/api/job/accum",
             Wrap([done_job](const httplib::Request& req, httplib::Response& res) {
               Query q(req, {"id"});
               auto job = done_job(q);
               std::lock_guard<std::mutex> l(job->mu);
               if (!job->has_accum) {
                 throw HttpError(404, "job " + std::to_string(job->id) +
                                          " has no accumulators (quality maximum "
                                          "or not a render)",
                                 "id", std::to_string(job->id));
               }
               std::string bytes(job->accum.data.size() * 2, '\0');
               for (size_t i = 0; i < job->accum.data.size(); ++i) {
                 bytes[2 * i] = static_cast<char>(job->accum.data[i] & 0xff);
                 bytes[2 * i + 1] = static_cast<char>(job->accum.data[i] >> 8);
               }
               res.set_header("X-Vrc-Width", std::to_string(job->accum.width));
               res.set_header("X-Vrc-Height", std::to_string(job->accum.height));
               res.set_header("X-Vrc-Bits", std::to_string(job->accum.bits));
               res.set_content(bytes, "application/octet-stream");
             }));

    http.Post("/api/job/cancel",
              Wrap([this](const httplib::Request& req, httplib::Response& res) {
                Query q(req, {"id"});
                auto job = FindJob(q);
                job->cancel = true;
                std::lock_guard<std::mutex> l(job->mu);
                SendJson(res, {{"id", job->id}, {"state", StateName(job->state)}});
              }));
  }
};

Server::Server(const ServerOptions& options) : impl_(std::make_unique<Impl>(options)) {}

Server::~Server() = default;

int Server::Bind() {
  const ServerOptions& o = impl_->opt;
  if (o.port < 0 || o.port > 65535) {
    throw Error("--port " + std::to_string(o.port) + ": must be 0 .. 65535");
  }
  std::string why;
  const int port = impl_->front.BindFront(o.host, o.port, &why);
  if (port <= 0) {
    throw Error("--port " + std::to_string(o.port) + " on --host '" + o.host +
                "': cannot bind (" + why + ")");
  }
  impl_->bound_port = port;
  return port;
}

void Server::Listen() {
  const ServerOptions& o = impl_->opt;
  http::FrontOptions f;
  f.limits.max_body_bytes = o.max_body_bytes;
  f.access.allowed_hosts = o.allowed_hosts;
  f.access.token = o.token;
  f.workers = o.http_threads;
  f.max_connections = o.max_connections;
  f.request_deadline_ms = o.request_deadline_ms;
  impl_->front.ServeFront(f);
}

void Server::Stop() { impl_->front.StopFront(); }

int Server::port() const { return impl_->bound_port; }

int Server::running_jobs() const { return impl_->RunningJobs(); }

int Server::kept_jobs() const { return impl_->KeptJobs(); }

}  // namespace vrc::host
