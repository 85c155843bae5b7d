// vrc serve: the interactive viewer, a local web page over the renderers.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "host/cli/commands.h"
#include "host/error.h"
#include "host/server.h"

namespace vrc::cli {

namespace {

struct ServeArgs {
  host::ServerOptions options;
  bool allow_remote = false;
};

bool IsLoopback(const std::string& h) {
  return h == "localhost" || h == "::1" || h.rfind("127.", 0) == 0;
}

int Run(ServeArgs& a) {
  host::ServerOptions& o = a.options;
  if (o.port < 0 || o.port > 65535) {
    throw host::Error("--port " + std::to_string(o.port) + ": must be 0 .. 65535");
  }
  if (o.max_running_jobs < 1 || o.max_running_jobs > 64) {
    throw host::Error("--max-jobs " + std::to_string(o.max_running_jobs) +
                      ": must be 1 .. 64");
  }
  if (!IsLoopback(o.host) && !a.allow_remote) {
    throw host::Error("--host '" + o.host +
                      "': not a loopback address; add --allow-remote to serve other "
                      "machines (anyone who reaches it can read every volume under "
                      "--root)");
  }
  // SIGINT and SIGTERM are taken by a thread of their own, which stops the
  // server; every other thread (the server's, the jobs') inherits the mask.
  // A shell starts background jobs with SIGINT ignored, which would make
  // `kill -INT` a no-op; the server stops on both, whatever it inherited.
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  host::Server server(o);
  const int port = server.Bind();
  const std::string shown_host = o.host.find(':') != std::string::npos
                                     ? "[" + o.host + "]" : o.host;
  std::printf("vrc serve: http://%s:%d/ (root %s; Ctrl-C stops)\n", shown_host.c_str(),
              port, o.root.c_str());
  std::fflush(stdout);
  std::thread stopper([&server, signals]() {
    int sig = 0;
    sigwait(&signals, &sig);
    server.Stop();
  });
  server.Listen();
  // Listen() also returns on its own failure: wake the stopper then.
  pthread_kill(stopper.native_handle(), SIGTERM);
  stopper.join();
  std::printf("vrc serve: stopped\n");
  return 0;
}

}  // namespace

void RegisterServe(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* c = app.add_subcommand(
      "serve", "the interactive viewer: a local web page over the renderers");
  c->add_option("--root", args->options.root,
                "folder whose volumes (.vdt) and maps (.vmt) are served (default .)");
  c->add_option("--port", args->options.port, "TCP port (default 8180; 0 = any free)");
  c->add_option("--host", args->options.host,
                "address to listen on (default 127.0.0.1, this machine only)");
  c->add_flag("--allow-remote", args->allow_remote,
              "allow a --host that other machines can reach");
  c->add_option("--max-jobs", args->options.max_running_jobs,
                "renders and analyses running at once (default 3)");
  c->add_flag("--quiet", args->options.quiet, "no request log on stderr");
  c->callback([args]() {
    const int rc = Run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vrc::cli
