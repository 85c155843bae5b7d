// SPDX-License-Identifier: MIT
// `vrc serve`'s HTTP side: the server's state and its routes. What the routes
// call lives beside it, one concern a file: serve_request (reading
// parameters), serve_paths (files under the root), serve_cache (loaded
// volumes), serve_maps (map tables for the editor), serve_views (render
// requests and their jobs), serve_jobs (the job table); http_front and
// http_guard read the requests before httplib does.
#include "host/serve/server.h"

#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "host/core/error.h"
#include "host/core/json_stamp.h"
#include "host/analysis/histogram.h"
#include "host/serve/http_front.h"
#include "host/core/map_table.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/serve/assets.h"
#include "host/serve/cache.h"
#include "host/serve/jobs.h"
#include "host/serve/maps.h"
#include "host/serve/paths.h"
#include "host/serve/request.h"
#include "host/serve/views.h"
#include "host/core/view_fit.h"
#include "host/core/volume.h"

namespace vrc::host {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace serve;  // NOLINT: this file is the serve layer's top

namespace {

// The options with their floors.
ServerOptions Normalized(ServerOptions o) {
  if (o.max_running_jobs < 1) o.max_running_jobs = 1;
  if (o.max_kept_jobs < o.max_running_jobs) o.max_kept_jobs = o.max_running_jobs;
  if (o.http_threads < 2) o.http_threads = 2;
  if (o.max_cached_volumes < 1) o.max_cached_volumes = 1;
  if (o.max_clients < 1) o.max_clients = 1;
  return o;
}

std::string MakeTempDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/vrc-serve-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!mkdtemp(buf.data())) throw Error("vrc serve: cannot make a temporary folder " + templ);
  return buf.data();
}

}  // namespace

struct Server::Impl {
  ServerOptions opt;
  fs::path root;
  http::FrontServer front;  // the HTTP library behind vrc's own read layer
  httplib::Server& http = front;
  std::string temp_dir;
  std::atomic<int> bound_port{0};
  std::atomic<int64_t> temp_seq{0};
  VolumeCache cache;
  JobTable jobs;
  Clients clients;
  ViewContext ctx;

  explicit Impl(const ServerOptions& o)
      : opt(Normalized(o)),
        root(CanonicalRoot(o.root)),
        temp_dir(MakeTempDir()),
        cache(root, opt.max_cached_volumes),
        jobs(opt.max_running_jobs, opt.max_kept_jobs, opt.max_kept_job_bytes,
             opt.progress_observer),
        clients(opt.max_clients) {
    ctx.root = root;
    ctx.cache = &cache;
    ctx.temp_dir = temp_dir;
    ctx.temp_seq = &temp_seq;
    ctx.render_threads = opt.render_threads;
    ctx.max_gradient_bytes = opt.max_gradient_bytes;
    HttpSetup();
    AssetRoutes();
    InfoRoutes();
    MapRoutes();
    ViewRoutes();
    JobRoutes();
  }

  ~Impl() {
    http.stop();
    jobs.CancelAll();
    std::error_code ec;
    fs::remove_all(temp_dir, ec);
  }

  // The client a request comes from: the X-Vrc-Client token POST
  // /api/session issued. Jobs answer only to the client that started them.
  std::string ClientOf(const httplib::Request& req) {
    const std::string t = req.get_header_value("X-Vrc-Client");
    if (t.empty()) {
      throw HttpError(403, "header 'X-Vrc-Client' '': required for jobs; POST "
                           "/api/session for a token",
                      "X-Vrc-Client", "");
    }
    if (!clients.Known(t)) {
      throw HttpError(403, "header 'X-Vrc-Client' '" + Shown(t) +
                               "': not a client of this server; POST /api/session "
                               "for a token",
                      "X-Vrc-Client", Shown(t));
    }
    return t;
  }

  std::shared_ptr<Job> FindJob(const httplib::Request& req, const Query& q) {
    const std::string id = q.String("id");
    if (id.size() != 32 || id.find_first_not_of("0123456789abcdef") != std::string::npos) {
      throw ParamError("id", id, "expected a job id (32 hex digits)");
    }
    return jobs.Find(id, ClientOf(req));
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

  // Limits, the request log, the method and type checks, the security
  // headers and the error pages, before any route.
  void HttpSetup() {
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
      if (req.method == "POST" && !http::IsJsonContentType(req.get_header_value("Content-Type"))) {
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
  }

  // The page: host/serve/web/, embedded (host/serve/assets.h).
  void AssetRoutes() {
    auto asset = [this](const std::string& path, const WebAsset& a) {
      http.Get(path, [&a](const httplib::Request&, httplib::Response& res) {
        res.set_content(a.data, a.size, a.type);
      });
    };
    for (const WebAsset& a : WebAssets()) asset(a.path, a);
    asset("/", *FindWebAsset("/"));
  }

  // What the server offers, its files, a volume, a histogram.
  void InfoRoutes() {
    http.Get("/api/info", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {});
      // The registry's table: the page builds its engine and core lists
      // from it. The viewer renders with the engines that run at once.
      json table = json::array(), names = json::array(), widths = json::array();
      for (const json& e : EnginesJson()) {
        if (!e["concurrent"].get<bool>()) continue;
        table.push_back(e);
        names.push_back(e["name"]);
        if (e["name"] == "rtl") widths = e["cores"][0]["widths"];
      }
      json info = {{"name", "vrc serve"},
                   {"root", root.filename().string()},
                   {"engines", names},
                   {"engine_table", table},
                   {"qualities", {"standard", "maximum", "custom"}},
                   {"rtl_widths", widths},
                   {"presets", PresetNames()},
                   // The shading fields' choices and defaults (docs/SERVE.md);
                   // engine_table says which engines and cores shade.
                   {"shading", ShadingInfo()},
                   {"max_body_bytes", opt.max_body_bytes},
                   {"max_running_jobs", opt.max_running_jobs},
                   {"max_kept_jobs", opt.max_kept_jobs},
                   {"max_kept_job_bytes", opt.max_kept_job_bytes},
                   {"running_jobs", jobs.Running()},
                   {"kept_jobs", jobs.Kept()}};
      SendJson(res, StampJson(info));
    }));

    http.Get("/api/files", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {});
      SendJson(res, FilesJson(root, opt.max_listed_files));
    }));

    http.Get("/api/volume", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {"path"});
      const std::string rel = q.String("path");
      const auto vol = cache.Get(VolumePath(root, rel, "path"));
      const VolumeStats s = ComputeStats(*vol);
      // The file's values (value = stored * value_scale + value_offset: int16
      // signed, scaling applied), what the page shows; min .. max are stored.
      const ValueMapping vm = ValueMappingOf(*vol);
      SendJson(res, {{"path", rel},
                     {"value_scale", vm.scale},
                     {"value_offset", vm.offset},
                     {"value_whole", vm.whole},
                     {"value_min", vm.Value(s.min)},
                     {"value_max", vm.Value(s.max)},
                     {"value_mean", vm.Value(s.mean)},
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
               const auto vol = cache.Get(VolumePath(root, rel, "path"));
               const Histogram h =
                   ComputeHistogram(*vol, static_cast<uint32_t>(bins), "bins");
               json b = json::array();
               for (const HistogramBin& x : h.bins) b.push_back({x.lo, x.hi, x.count});
               SendJson(res, {{"path", rel}, {"bits", h.bits}, {"min", h.min},
                              {"max", h.max}, {"total", h.total}, {"bins", b}});
             }));

    // A map for the editor: sampled curves and control points of each
    // component, from a file, a preset, or a file/preset with edits.
  }

  // The map editor's: a map described, a map saved.
  void MapRoutes() {
    http.Post("/api/map", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      const int64_t bits = f.Int("bits", 0, kMinBits, kMaxBits);
      if (!bits) throw ParamError("bits", "", "required: the volume's bits 8 .. 16");
      const json* spec = f.Get("map");
      if (!spec) throw ParamError("map", "", "required");
      f.CheckNoOthers();
      const MapTable m = BuildMap(root, *spec, static_cast<int>(bits), "the volume");
      SendJson(res, MapEditorJson(m, *spec, static_cast<int>(bits)));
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
                const MapTable m = BuildMap(root, *spec, static_cast<int>(bits), "the volume");
                SaveVmt(m, target);
                SendJson(res, {{"path", rel}, {"bits", bits}});
              }));
  }

  // The jobs of a view: render, badge, analysis.
  void ViewRoutes() {
    http.Post("/api/render", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      const std::string client = ClientOf(req);
      auto pv = std::make_shared<PreparedView>(Prepare(ctx, f));
      auto job = jobs.Start("render", client, [this, pv](Job& j) { RenderJob(ctx, j, *pv); });
      SendJson(res, {{"job", job->id}}, 202);
    }));

    http.Post("/api/compare", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      const std::string client = ClientOf(req);
      auto pv = std::make_shared<PreparedView>(Prepare(ctx, f));
      auto job = jobs.Start("compare", client, [pv](Job& j) { CompareJob(j, *pv); });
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
                const std::string client = ClientOf(req);
                auto pv = std::make_shared<PreparedView>(Prepare(ctx, f));
                auto job = jobs.Start("analysis", client, [this, pv, lo, hi](Job& j) {
                  AnalysisJob(ctx, j, *pv, static_cast<int>(lo), static_cast<int>(hi));
                });
                SendJson(res, {{"job", job->id}}, 202);
              }));
  }

  // A job's state, its image and accumulators; cancelling it. Every one
  // answers only to the client that started the job.
  void JobRoutes() {
    // A client's token: the page asks for one when it loads; a script once.
    http.Post("/api/session", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      const json body = ParseBody(req);
      Fields f(body, "");
      f.CheckNoOthers();
      SendJson(res, {{"client", clients.Issue()}, {"header", "X-Vrc-Client"}});
    }));

    http.Get("/api/job", Wrap([this](const httplib::Request& req, httplib::Response& res) {
      Query q(req, {"id", "wait"});
      // wait=MS: answer when the job ends or after MS, whichever is first (a
      // dragged view's next frame is asked for as soon as one is done).
      const int64_t wait_ms = q.Int("wait", 0, 0, 2000);
      auto job = FindJob(req, q);
      std::unique_lock<std::mutex> l(job->mu);
      if (wait_ms > 0) job->WaitEnd(l, wait_ms);
      json j = {{"id", job->id},
                {"kind", job->kind},
                {"state", StateName(job->state)},
                {"progress", job->progress.load()},
                {"stage", job->stage},
                {"elapsed", job->Elapsed()}};
      if (!job->message.empty()) j["message"] = job->message;
      if (job->state == JobState::kDone) {
        j["result"] = job->result;
        j["has_image"] = job->png != nullptr && !job->png->empty();
        j["has_accum"] = job->accum != nullptr;
      }
      SendJson(res, j);
    }));

    auto done_job = [this](const httplib::Request& req, const Query& q) {
      auto job = FindJob(req, q);
      std::unique_lock<std::mutex> l(job->mu);
      if (job->state != JobState::kDone) {
        throw HttpError(409, "job " + job->id + " is " + StateName(job->state) + ", not done",
                        "id", job->id);
      }
      return job;
    };

    http.Get("/api/job/image",
             Wrap([done_job](const httplib::Request& req, httplib::Response& res) {
               Query q(req, {"id"});
               auto job = done_job(req, q);
               std::lock_guard<std::mutex> l(job->mu);
               if (!job->png || job->png->empty()) {
                 throw HttpError(404, "job " + job->id + " has no image", "id", job->id);
               }
               http::SetSharedContent(res, job->png, "image/png");
             }));

    http.Get("/api/job/accum",
             Wrap([done_job](const httplib::Request& req, httplib::Response& res) {
               Query q(req, {"id"});
               auto job = done_job(req, q);
               std::lock_guard<std::mutex> l(job->mu);
               if (!job->accum) {
                 throw HttpError(404, "job " + job->id +
                                          " has no accumulators (quality maximum "
                                          "or not a render)",
                                 "id", job->id);
               }
               res.set_header("X-Vrc-Width", std::to_string(job->accum_width));
               res.set_header("X-Vrc-Height", std::to_string(job->accum_height));
               res.set_header("X-Vrc-Bits", std::to_string(job->accum_bits));
               http::SetSharedContent(res, job->accum, "application/octet-stream");
             }));

    http.Post("/api/job/cancel",
              Wrap([this](const httplib::Request& req, httplib::Response& res) {
                Query q(req, {"id"});
                auto job = FindJob(req, q);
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
  f.response_deadline_ms = o.response_deadline_ms;
  f.max_pending_bytes = o.max_pending_bytes;
  impl_->front.ServeFront(f);
}

void Server::Stop() { impl_->front.StopFront(); }

int Server::port() const { return impl_->bound_port; }

int Server::running_jobs() const { return impl_->jobs.Running(); }

int Server::kept_jobs() const { return impl_->jobs.Kept(); }

uint64_t Server::kept_job_bytes() const { return impl_->jobs.KeptBytes(); }

}  // namespace vrc::host
