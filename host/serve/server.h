// SPDX-License-Identifier: MIT
// `vrc serve`: the 1998 application's windows (render, options, map editor,
// histogram, analysis) as a local web page and a small JSON API over the same
// renderers the command line uses. Safe by default: loopback only, files only
// under one root folder, bounded requests and jobs.
#ifndef VRC_HOST_SERVE_SERVER_H_
#define VRC_HOST_SERVE_SERVER_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vrc::host {

struct ServerOptions {
  std::string root = ".";        // volumes and maps are served from here only
  std::string host = "127.0.0.1";
  int port = 8180;               // 0: any free port (see Server::port())
  size_t max_body_bytes = 4u << 20;  // larger request bodies get 413
  int max_running_jobs = 3;      // more at once get 429
  int max_kept_jobs = 32;        // finished jobs kept for their results
  // The bytes the kept results (images, accumulators) may hold together;
  // the oldest are dropped past it (a 16-Mpixel render holds ~200 MB).
  uint64_t max_kept_job_bytes = uint64_t{512} << 20;
  int max_clients = 4096;        // tokens of POST /api/session remembered
  int http_threads = 8;          // worker threads of the HTTP server
  // Who may connect (issue 14). Without a token, the Host header must name a
  // loopback address, localhost or one of `allowed_hosts`, with the port;
  // with one, any Host is answered but every request must carry the token.
  std::vector<std::string> allowed_hosts;
  std::string token;
  int max_connections = 128;          // held at once; more get 503 at once
  int request_deadline_ms = 10000;    // to send a whole request
  int response_deadline_ms = 30000;   // to take a whole answer
  // Answer bytes copied for clients that read slowly, all together (images
  // and accumulators are shared with the job, not copied).
  size_t max_pending_bytes = size_t{128} << 20;
  int max_cached_volumes = 2;    // loaded volumes kept in memory
  // The voxel gradients of the last shaded volume are kept (12 bytes a
  // voxel) when they take at most this, so that a dragged light does not
  // rebuild them every frame; a larger volume's are built per render.
  uint64_t max_gradient_bytes = uint64_t{256} << 20;
  int max_listed_files = 2000;   // entries of /api/files
  // Worker threads of one software render (0: all cores). Kept at 1 so that
  // cancelling (which throws out of the progress callback) stays safe for
  // engines that join worker threads without catching.
  int render_threads = 1;
  bool quiet = false;            // no request log on stderr
  // Called on every progress report of every job, before the cancel check
  // (tests use it to keep a job in flight); may be empty.
  std::function<void(const std::string& kind, double fraction)> progress_observer;
};

// Resolves `rel`, a path relative to `root`, and checks that it names an
// existing regular file inside `root` after every symlink is followed.
// Refuses empty paths, absolute paths, NUL bytes, backslashes, "." and ".."
// components and anything whose canonical form leaves the root. Throws
// Error naming `param` and the value. Returns the canonical path.
std::string ResolveUnderRoot(const std::string& root, const std::string& rel,
                             const std::string& param);
// The same for a file that may not exist yet (a save target): its folder
// must exist inside the root and the name must end in `extension`.
std::string ResolveNewUnderRoot(const std::string& root, const std::string& rel,
                                const std::string& param,
                                const std::string& extension);

class Server {
 public:
  // Throws Error when the root is not a folder.
  explicit Server(const ServerOptions& options);
  ~Server();  // stops listening, cancels and joins every job
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds the socket; throws Error naming host and port when it cannot.
  // Returns the bound port (the free one picked when options.port is 0).
  int Bind();
  // Serves until Stop(); Bind() first.
  void Listen();
  // Thread-safe; makes Listen() return.
  void Stop();
  int port() const;
  // Jobs currently running (for tests and the status endpoint).
  int running_jobs() const;
  // Jobs held (running or finished).
  int kept_jobs() const;
  // The bytes the finished jobs' results hold.
  uint64_t kept_job_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vrc::host

#endif  // VRC_HOST_SERVE_SERVER_H_
