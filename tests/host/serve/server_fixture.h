// SPDX-License-Identifier: MIT
// The viewer tests' scene and server: a fresh root with a few volumes, maps
// and symlinks, and a Server on a free loopback port in a thread of its own
// (shared by server_test.cc and server_limits_test.cc).
#ifndef VRC_TESTS_HOST_SERVE_SERVER_FIXTURE_H_
#define VRC_TESTS_HOST_SERVE_SERVER_FIXTURE_H_

#include "host/serve/server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "host/core/error.h"
#include "host/core/json_stamp.h"
#include "host/io/image.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/analysis/analysis.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"
#include "host/serve/views.h"
#include "tests/host/test_util.h"


namespace vrc::host {

namespace fs = std::filesystem;
using json = nlohmann::json;
using vrc::test::TempDir;

// A small scene under a fresh root: a random 8-bit volume, a 16-bit one, the
// gray map, a sub-folder, a hidden file and a symlink that points outside.
struct Scene {
  TempDir root, outside;
  Volume vol;
  unsigned seed = 0;
  Scene() {
    seed = vrc::test::Seed();
    std::mt19937 rng(seed);
    vol = vrc::test::RandomVolume(rng, 24, 20, 16, 8);
    SaveVdt(vol, root.File("vol.vdt"));
    SaveVmt(PresetMap("gray", 8), root.File("gray.vmt"));
    fs::create_directory(root.File("sub"));
    SaveVdt(vrc::test::RandomVolume(rng, 8, 8, 8, 16), root.File("sub/deep.vdt"));
    SaveVdt(vol, root.File(".hidden.vdt"));
    SaveVdt(vol, outside.File("secret.vdt"));
    fs::create_symlink(outside.File("secret.vdt"), root.File("escape.vdt"));
    fs::create_symlink(root.File("vol.vdt"), root.File("alias.vdt"));
    fs::create_symlink(outside.path(), root.File("outdir"));
  }
};

inline int OpenFds() {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
    (void)e;
    ++n;
  }
  return n;
}

inline long RssKiB() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

// Sends raw bytes on a fresh connection and reads whatever comes back.
inline std::string RawExchange(int port, const std::string& bytes, bool half_close,
                        int timeout_s = 3) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  timeval tv{timeout_s, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string got;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) break;
      sent += static_cast<size_t>(n);
    }
    if (half_close) ::shutdown(fd, SHUT_WR);
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.append(buf, static_cast<size_t>(n));
      if (got.size() > (1u << 20)) break;
    }
  }
  ::close(fd);
  return got;
}

// A server on a free loopback port, serving a Scene, in a thread of its own.
class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(ServerOptions{}); }
  void TearDown() override { Shut(); }

  void Start(ServerOptions o) {
    o.root = scene_.root.path();
    o.host = "127.0.0.1";
    o.port = 0;
    o.quiet = true;
    server_ = std::make_unique<Server>(o);
    port_ = server_->Bind();
    ASSERT_GT(port_, 0);
    thread_ = std::thread([this] { server_->Listen(); });
    for (int i = 0; i < 200; ++i) {
      auto r = Client().Get("/api/info");
      if (r && r->status == 200) {
        client_ = NewClient();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    FAIL() << "the server did not answer on port " << port_;
  }

  // A client token from POST /api/session (every job request carries one).
  std::string NewClient() const {
    httplib::Client c("127.0.0.1", port_);
    auto r = c.Post("/api/session", "{}", "application/json");
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
    if (!r) return "";
    const json j = json::parse(r->body, nullptr, false);
    EXPECT_EQ(j.value("client", "").size(), 32u) << r->body;
    return j.value("client", "");
  }

  void Shut() {
    if (!server_) return;
    server_->Stop();
    thread_.join();
    server_.reset();
  }

  httplib::Client Client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5, 0);
    c.set_read_timeout(20, 0);
    if (!client_.empty()) c.set_default_headers({{"X-Vrc-Client", client_}});
    return c;
  }

  // POST `body` as JSON; returns status and the parsed answer.
  std::pair<int, json> Post(const std::string& path, const json& body) const {
    return PostRaw(path, body.dump());
  }
  std::pair<int, json> PostRaw(const std::string& path, const std::string& body,
                               const char* type = "application/json") const {
    auto r = Client().Post(path.c_str(), body, type);
    if (!r) return {0, json()};
    return {r->status, json::parse(r->body, nullptr, false)};
  }
  std::pair<int, json> Get(const std::string& path) const {
    auto r = Client().Get(path.c_str());
    if (!r) return {0, json()};
    return {r->status, json::parse(r->body, nullptr, false)};
  }

  // Polls a job until it is no longer running.
  json Wait(const std::string& id, double seconds = 30) const {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(seconds * 1000));
    for (;;) {
      auto [status, j] = Get("/api/job?id=" + id);
      EXPECT_EQ(status, 200) << j.dump();
      if (status != 200 || j["state"] != "running") return j;
      if (std::chrono::steady_clock::now() > end) {
        ADD_FAILURE() << "job " << id << " still running after " << seconds << " s";
        return j;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  json RenderDone(const json& body) const {
    auto [status, j] = Post("/api/render", body);
    EXPECT_EQ(status, 202) << j.dump();
    if (status != 202) return json();
    json done = Wait(j["job"].get<std::string>());
    EXPECT_EQ(done["state"], "done") << done.dump();
    return done;
  }

  AccumImage Accum(const std::string& id) const {
    auto r = Client().Get(("/api/job/accum?id=" + id).c_str());
    AccumImage a;
    if (!r || r->status != 200) {
      ADD_FAILURE() << "no accumulators for job " << id;
      return a;
    }
    a = AccumImage(std::stoul(r->get_header_value("X-Vrc-Width")),
                   std::stoul(r->get_header_value("X-Vrc-Height")),
                   std::stoi(r->get_header_value("X-Vrc-Bits")));
    EXPECT_EQ(r->body.size(), a.data.size() * 2);
    for (size_t i = 0; i < a.data.size() && 2 * i + 1 < r->body.size(); ++i) {
      a.data[i] = static_cast<uint16_t>(static_cast<uint8_t>(r->body[2 * i]) |
                                        static_cast<uint8_t>(r->body[2 * i + 1]) << 8);
    }
    return a;
  }

  Scene scene_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::string client_;
};

}  // namespace vrc::host

#endif  // VRC_TESTS_HOST_SERVE_SERVER_FIXTURE_H_
