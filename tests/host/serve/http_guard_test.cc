// SPDX-License-Identifier: MIT
// Issue 14, the viewer's findings 1-3: the Host check (DNS rebinding), the
// token of --allow-remote, 405 and exact Content-Type, slow clients against
// a whole-request deadline, the bound on connections, and chunked bodies
// under the same limit as plain ones. The reader (host/serve/http_guard.h) alone,
// then a live server on a free loopback port.
#include "host/serve/http_guard.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "host/core/map_table.h"
#include "host/serve/assets.h"
#include "host/serve/server.h"
#include "host/core/volume.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

using Clock = std::chrono::steady_clock;
using vrc::test::TempDir;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// --- The reader and the checks, without sockets. ---

http::RequestReader::State FeedAll(http::RequestReader& r, const std::string& s) {
  return r.Feed(s.data(), s.size());
}

TEST(HttpReader, ChunkedBodyIsDecodedAndReframed) {
  http::RequestReader r{http::Limits{}};
  const std::string req =
      "POST /api/map HTTP/1.1\r\nHost: localhost:1\r\nTransfer-Encoding: chunked\r\n"
      "Content-Type: application/json\r\n\r\n4;ext=1\r\nWiki\r\n5\r\npedia\r\n0\r\n"
      "X-Trailer: t\r\n\r\n";
  ASSERT_EQ(FeedAll(r, req), http::RequestReader::State::kDone) << r.error();
  EXPECT_EQ(r.request().body, "Wikipedia");
  const std::string n = r.request().Normalized();
  EXPECT_NE(n.find("Content-Length: 9\r\n"), std::string::npos) << n;
  EXPECT_EQ(n.find("ransfer-"), std::string::npos) << n;
  EXPECT_EQ(n.substr(n.size() - 9), "Wikipedia");
}

TEST(HttpReader, AnySplitOfTheBytesGivesTheSameRequest) {
  const unsigned seed = vrc::test::Seed();
  std::mt19937 rng(seed);
  const std::string req =
      "POST /api/render HTTP/1.1\r\nHost: 127.0.0.1:8180\r\nTransfer-Encoding: chunked\r\n"
      "\r\n1a\r\nabcdefghijklmnopqrstuvwxyz\r\n3\r\n123\r\n0\r\n\r\n";
  for (int trial = 0; trial < 200; ++trial) {
    http::RequestReader r{http::Limits{}};
    size_t pos = 0;
    while (pos < req.size()) {
      const size_t n = std::min<size_t>(req.size() - pos, 1 + rng() % 7);
      r.Feed(req.data() + pos, n);
      pos += n;
    }
    ASSERT_EQ(r.state(), http::RequestReader::State::kDone) << r.error();
    EXPECT_EQ(r.request().body, "abcdefghijklmnopqrstuvwxyz123");
  }
}

TEST(HttpReader, ChunkedAndPlainBodiesShareTheLimit) {
  http::Limits lim;
  lim.max_body_bytes = 4u << 20;
  // A 40 MB chunked body is refused once it passes 4 MiB, not read whole.
  http::RequestReader r(lim);
  FeedAll(r, "POST /api/render HTTP/1.1\r\nHost: localhost:1\r\n"
             "Transfer-Encoding: chunked\r\n\r\n");
  const std::string chunk = "100000\r\n" + std::string(1u << 20, '{') + "\r\n";
  size_t fed = 0;
  for (int i = 0; i < 40 && r.state() == http::RequestReader::State::kNeedMore; ++i) {
    FeedAll(r, chunk);
    fed += chunk.size();
  }
  EXPECT_EQ(r.state(), http::RequestReader::State::kError);
  EXPECT_EQ(r.error_status(), 413);
  EXPECT_LE(fed, 5 * chunk.size()) << "fed " << fed << " bytes before refusing";
  // A Content-Length above it is refused before any body byte.
  http::RequestReader p(lim);
  FeedAll(p, "POST / HTTP/1.1\r\nHost: localhost:1\r\nContent-Length: 4194305\r\n\r\n");
  EXPECT_EQ(p.state(), http::RequestReader::State::kError);
  EXPECT_EQ(p.error_status(), 413);
  // Exactly the limit passes.
  http::RequestReader q(lim);
  FeedAll(q, "POST / HTTP/1.1\r\nHost: localhost:1\r\nContent-Length: 4194304\r\n\r\n" +
                 std::string(4u << 20, ' '));
  EXPECT_EQ(q.state(), http::RequestReader::State::kDone);
}

TEST(HttpReader, RefusesAmbiguousFraming) {
  const std::pair<const char*, int> cases[] = {
      {"POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 3\r\nContent-Length: 4\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\nHost: a\r\nContent-Length: -3\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\nHost: a\r\nTransfer-Encoding: gzip\r\n\r\n", 501},
      {"GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 400},
      {"GET / HTTP/1.1\r\n\r\n", 400},
      {"GET / HTTP/2.0\r\nHost: a\r\n\r\n", 505},
      {"GET / HTTP/1.1\r\nHost: a\r\n folded\r\n\r\n", 400},
      {"GET / HTTP/1.1\r\nBad Name: x\r\nHost: a\r\n\r\n", 400},
      {"GET /a b HTTP/1.1\r\nHost: a\r\n\r\n", 400},
  };
  for (const auto& [text, status] : cases) {
    http::RequestReader r{http::Limits{}};
    FeedAll(r, text);
    EXPECT_EQ(r.state(), http::RequestReader::State::kError) << text;
    EXPECT_EQ(r.error_status(), status) << text << ": " << r.error();
  }
  http::RequestReader big{http::Limits{}};
  FeedAll(big, "GET / HTTP/1.1\r\nX: " + std::string(20000, 'a'));
  EXPECT_EQ(big.error_status(), 431);
}

// The normalized form the HTTP library reads adds Content-Length and
// Connection: a request whose normalized form would break the limits is
// refused (fuzz_http found one with 100 headers that read, normalized, as
// 101: "more than 100 headers").
TEST(HttpRequest, TheNormalizedFormStaysWithinTheLimits) {
  auto with_headers = [](int n) {
    std::string t = "GET / HTTP/1.1\r\nHost: a\r\n";
    for (int i = 1; i < n; ++i) t += "X" + std::to_string(i) + ": v\r\n";
    return t + "\r\n";
  };
  http::RequestReader ok{http::Limits{}};
  FeedAll(ok, with_headers(98));
  ASSERT_EQ(ok.state(), http::RequestReader::State::kDone) << ok.error();
  http::RequestReader again{http::Limits{}};
  const std::string n = ok.request().Normalized();
  FeedAll(again, n);
  EXPECT_EQ(again.state(), http::RequestReader::State::kDone) << again.error();
  http::RequestReader over{http::Limits{}};
  FeedAll(over, with_headers(99));
  EXPECT_EQ(over.error_status(), 431);
  EXPECT_EQ(over.error(), "more than 98 headers");
  // "X:v" a line reads back as "x: v", a byte longer: a head that fits only
  // without the spaces is refused.
  http::Limits lim;
  lim.max_header_bytes = 2048;
  std::string tight = "GET / HTTP/1.1\r\nHost:a\r\n";
  // 41 header lines of 47 bytes: 1,953 bytes as sent, 2,052 normalized with
  // the two added lines (Content-Length counted at its longest).
  for (int i = 0; i < 41; ++i) tight += "X" + std::to_string(i % 10) + ":" + std::string(42, 'v') + "\r\n";
  tight += "\r\n";
  ASSERT_LE(tight.size(), 2048u);
  http::RequestReader near{lim};
  FeedAll(near, tight);
  EXPECT_EQ(near.state(), http::RequestReader::State::kError);
  EXPECT_EQ(near.error(), "request headers longer than 2048 bytes");
}

TEST(HttpHost, OnlyExactLoopbackNamesWithThePort) {
  http::Access a;
  a.port = 8180;
  for (const char* ok : {"127.0.0.1:8180", "localhost:8180", "LocalHost:8180",
                         "[::1]:8180", "127.9.8.7:8180"}) {
    EXPECT_TRUE(http::HostAllowed(ok, a)) << ok;
  }
  for (const char* bad : {"127.0.0.1.rebind.example:8180", "127.0.0.1.rebind.example",
                          "127.0.0.1", "127.0.0.1:80", "127.0.0.1:8181", "localhost",
                          "127.1:8180", "127.0.0.01:8180", "[::1]", "[::2]:8180",
                          "evil.example:8180", "", ":8180", "127.0.0.1:8180:1",
                          "127.0.0.1:+8180", "localhost.:8180"}) {
    EXPECT_FALSE(http::HostAllowed(bad, a)) << bad;
  }
  a.allowed_hosts = {"viewer.lan"};
  EXPECT_TRUE(http::HostAllowed("viewer.lan:8180", a));
  EXPECT_TRUE(http::HostAllowed("VIEWER.lan:8180", a));
  EXPECT_FALSE(http::HostAllowed("viewer.lan.evil:8180", a));
  a.port = 80;
  EXPECT_TRUE(http::HostAllowed("viewer.lan", a));
  EXPECT_TRUE(http::HostAllowed("localhost", a));
}

TEST(HttpCheck, MethodsAndTokens) {
  http::Access a;
  a.port = 5;
  auto req = [](const std::string& text) {
    http::RequestReader r{http::Limits{}};
    r.Feed(text.data(), text.size());
    EXPECT_EQ(r.state(), http::RequestReader::State::kDone) << text << r.error();
    return r.request();
  };
  for (const char* m : {"OPTIONS", "PUT", "DELETE", "PATCH", "TRACE", "CONNECT", "BREW"}) {
    const http::Verdict v = http::Check(req(std::string(m) + " /api/render HTTP/1.1\r\n"
                                            "Host: localhost:5\r\n\r\n"), a);
    EXPECT_EQ(v.status, 405) << m;
  }
  EXPECT_EQ(http::Check(req("GET / HTTP/1.1\r\nHost: localhost:5\r\n\r\n"), a).status, 0);
  a.token = "0123456789abcdef";
  // With a token, any Host: but the token, from the URL once, then a cookie.
  EXPECT_EQ(http::Check(req("GET / HTTP/1.1\r\nHost: box.lan:5\r\n\r\n"), a).status, 403);
  const http::Verdict url =
      http::Check(req("GET /?a=1&token=0123456789abcdef HTTP/1.1\r\nHost: box:5\r\n\r\n"), a);
  EXPECT_EQ(url.status, 303);
  EXPECT_EQ(url.location, "/?a=1");
  EXPECT_NE(url.set_cookie.find("vrc_token=0123456789abcdef"), std::string::npos);
  EXPECT_NE(url.set_cookie.find("HttpOnly"), std::string::npos);
  EXPECT_EQ(http::Check(req("GET /?token=0123456789abcdeX HTTP/1.1\r\nHost: b:5\r\n\r\n"),
                        a).status, 403);
  EXPECT_EQ(http::Check(req("GET / HTTP/1.1\r\nHost: b:5\r\nCookie: x=1; "
                            "vrc_token=0123456789abcdef\r\n\r\n"), a).status, 0);
  EXPECT_EQ(http::Check(req("GET / HTTP/1.1\r\nHost: b:5\r\n"
                            "X-Vrc-Token: 0123456789abcdef\r\n\r\n"), a).status, 0);
  EXPECT_EQ(http::Check(req("GET / HTTP/1.1\r\nHost: b:5\r\n"
                            "X-Vrc-Token: 0123456789abcde\r\n\r\n"), a).status, 403);
}

// --- A live server. ---

int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Reads until the peer closes or `seconds` pass.
std::string ReadAll(int fd, double seconds) {
  std::string got;
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<int>(seconds * 1000));
  char buf[4096];
  for (;;) {
    const int left = static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count());
    pollfd p{fd, POLLIN, 0};
    if (left <= 0 || ::poll(&p, 1, left) <= 0) break;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
  }
  return got;
}

std::string Exchange(int port, const std::string& bytes, double seconds = 5) {
  const int fd = Connect(port);
  if (fd < 0) return "";
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  std::string got = ReadAll(fd, seconds);
  ::close(fd);
  return got;
}

int StatusOf(const std::string& response) {
  return response.size() >= 12 && response.rfind("HTTP/1.1 ", 0) == 0
             ? std::atoi(response.c_str() + 9)
             : 0;
}

class GuardedServer : public ::testing::Test {
 protected:
  void Start(ServerOptions o) {
    std::mt19937 rng(1);
    SaveVdt(vrc::test::RandomVolume(rng, 8, 8, 8, 8), root_.File("vol.vdt"));
    SaveVmt(PresetMap("gray", 8), root_.File("gray.vmt"));
    o.root = root_.path();
    o.host = "127.0.0.1";
    o.port = 0;
    o.quiet = true;
    server_ = std::make_unique<Server>(o);
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Listen(); });
    host_ = "127.0.0.1:" + std::to_string(port_);
  }
  void TearDown() override {
    if (!server_) return;
    server_->Stop();
    thread_.join();
  }
  std::string Get(const std::string& path, const std::string& host,
                  const std::string& extra = "") const {
    return Exchange(port_, "GET " + path + " HTTP/1.1\r\nHost: " + host + "\r\n" + extra +
                               "\r\n");
  }
  std::string Post(const std::string& path, const std::string& body,
                   const std::string& type = "application/json",
                   const std::string& host = "") const {
    return Exchange(port_, "POST " + path + " HTTP/1.1\r\nHost: " +
                               (host.empty() ? host_ : host) + "\r\nContent-Type: " + type +
                               "\r\nContent-Length: " + std::to_string(body.size()) +
                               "\r\n\r\n" + body);
  }

  TempDir root_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::string host_;
};

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(GuardedServer, DnsRebindingNameCannotSaveOverAMap) {
  Start(ServerOptions{});
  const std::string before = FileText(root_.File("gray.vmt"));
  const std::string body =
      R"({"path": "gray.vmt", "overwrite": true, "map": {"preset": "spectral"}, "bits": 8})";
  const std::string r = Post("/api/map/save", body, "application/json",
                             "127.0.0.1.rebind.example:" + std::to_string(port_));
  EXPECT_EQ(StatusOf(r), 403) << r;
  EXPECT_NE(r.find("refused"), std::string::npos) << r;
  EXPECT_EQ(FileText(root_.File("gray.vmt")), before);
  EXPECT_EQ(StatusOf(Get("/api/histogram?path=vol.vdt", "127.0.0.1.x:" +
                                                            std::to_string(port_))), 403);
  EXPECT_EQ(StatusOf(Get("/api/info", "127.0.0.1")), 403);  // no port: not this one
  EXPECT_EQ(StatusOf(Get("/api/info", host_)), 200);
  EXPECT_EQ(StatusOf(Get("/api/info", "localhost:" + std::to_string(port_))), 200);
}

TEST_F(GuardedServer, AllowedHostNamesAreAnswered) {
  ServerOptions o;
  o.allowed_hosts = {"viewer.lan"};
  Start(o);
  EXPECT_EQ(StatusOf(Get("/api/info", "viewer.lan:" + std::to_string(port_))), 200);
  EXPECT_EQ(StatusOf(Get("/api/info", "other.lan:" + std::to_string(port_))), 403);
}

TEST_F(GuardedServer, TokenOnceInTheUrlThenACookie) {
  ServerOptions o;
  o.token = "feedfacefeedfacefeedfacefeedface";
  Start(o);
  const std::string any = "box.example:" + std::to_string(port_);
  EXPECT_EQ(StatusOf(Get("/api/info", any)), 403);
  const std::string r = Get("/?token=" + o.token, any);
  EXPECT_EQ(StatusOf(r), 303) << r;
  EXPECT_NE(r.find("Location: /\r\n"), std::string::npos) << r;
  EXPECT_NE(r.find("Set-Cookie: vrc_token=" + o.token), std::string::npos) << r;
  EXPECT_EQ(StatusOf(Get("/api/info", any, "Cookie: vrc_token=" + o.token + "\r\n")), 200);
  EXPECT_EQ(StatusOf(Get("/api/info", any, "X-Vrc-Token: " + o.token + "\r\n")), 200);
  EXPECT_EQ(StatusOf(Get("/api/info", any, "X-Vrc-Token: nope\r\n")), 403);
}

// The page's files are GET routes by the form of their names: every one
// embedded has it, and nothing that could name another folder does.
TEST(HttpRoutes, ThePagesFilesAreGetRoutes) {
  ASSERT_GE(serve::WebAssets().size(), 4u);
  for (const serve::WebAsset& a : serve::WebAssets()) {
    EXPECT_STREQ(http::RouteMethod(a.path), "GET") << a.path;
    EXPECT_EQ(serve::FindWebAsset(a.path), &a) << a.path;
  }
  EXPECT_STREQ(http::RouteMethod("/"), "GET");
  EXPECT_EQ(serve::FindWebAsset("/"), serve::FindWebAsset("/index.html"));
  EXPECT_STREQ(http::RouteMethod("/api/render"), "POST");
  for (const char* p : {"/../app.js", "/a/b.js", "/App.js", "/app.jsx", "/.js", "//app.js",
                        "/app.js/", "/app", "app.js", "/app.js\\x"}) {
    EXPECT_STREQ(http::RouteMethod(p), "") << p;
    EXPECT_EQ(serve::FindWebAsset(p), nullptr) << p;
  }
}

TEST_F(GuardedServer, WrongMethodsAre405AndTheTypeMustBeExact) {
  Start(ServerOptions{});
  for (const char* m : {"OPTIONS", "PUT", "DELETE"}) {
    const std::string r = Exchange(port_, std::string(m) + " /api/render HTTP/1.1\r\nHost: " +
                                              host_ + "\r\nContent-Length: 0\r\n\r\n");
    EXPECT_EQ(StatusOf(r), 405) << m << ": " << r;
  }
  const std::string g = Get("/api/render", host_);
  EXPECT_EQ(StatusOf(g), 405) << g;
  EXPECT_NE(g.find("Allow: POST"), std::string::npos) << g;
  EXPECT_EQ(StatusOf(Post("/api/info", "{}")), 405);
  // A module of the page is GET too (POST: 405; a name not served: 404).
  EXPECT_EQ(StatusOf(Post("/shade.js", "{}")), 405);
  EXPECT_EQ(StatusOf(Get("/nothere.js", host_)), 404);
  const std::string body = R"({"bits": 8, "map": {"preset": "gray"}})";
  EXPECT_EQ(StatusOf(Post("/api/map", body)), 200);
  for (const char* t : {"application/jsonp", "application/json; x=1", "text/plain",
                        "application/x-www-form-urlencoded"}) {
    EXPECT_EQ(StatusOf(Post("/api/map", body, t)), 415) << t;
  }
}

TEST_F(GuardedServer, ChunkedBodyAboveTheLimitIs413) {
  Start(ServerOptions{});
  const int fd = Connect(port_);
  ASSERT_GE(fd, 0);
  const std::string head = "POST /api/render HTTP/1.1\r\nHost: " + host_ +
                           "\r\nContent-Type: application/json\r\n"
                           "Transfer-Encoding: chunked\r\n\r\n";
  ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
  const std::string chunk = "100000\r\n" + std::string(1u << 20, '{') + "\r\n";
  const auto t0 = Clock::now();
  size_t sent = 0;
  for (int i = 0; i < 40; ++i) {
    const ssize_t n = ::send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  const std::string r = ReadAll(fd, 5);
  ::close(fd);
  EXPECT_EQ(StatusOf(r), 413) << r.substr(0, 200) << " after " << sent << " bytes";
  EXPECT_LT(SecondsSince(t0), 5.0);
}

TEST_F(GuardedServer, SixtyFourSlowClientsLeaveOthersAnswered) {
  Start(ServerOptions{});
  std::atomic<bool> stop{false};
  std::vector<int> slow;
  for (int i = 0; i < 64; ++i) {
    const int fd = Connect(port_);
    ASSERT_GE(fd, 0);
    slow.push_back(fd);
  }
  // Each sends one byte of its headers every 100 ms.
  std::thread trickle([&] {
    const std::string text = "GET /api/info HTTP/1.1\r\nHost: " + host_ + "\r\nX-Slow: " +
                             std::string(400, 'z');
    for (size_t k = 0; k < text.size() && !stop; ++k) {
      for (int fd : slow) ::send(fd, &text[k], 1, MSG_NOSIGNAL | MSG_DONTWAIT);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  double worst = 0;
  for (int i = 0; i < 10; ++i) {
    const auto t0 = Clock::now();
    const std::string r = Get("/api/info", host_);
    worst = std::max(worst, SecondsSince(t0));
    EXPECT_EQ(StatusOf(r), 200) << r;
  }
  EXPECT_LT(worst, 1.0) << "slowest answer beside 64 slow clients";
  stop = true;
  trickle.join();
  for (int fd : slow) ::close(fd);
}

TEST_F(GuardedServer, TheDeadlineIsForTheWholeRequestNotEachByte) {
  ServerOptions o;
  o.request_deadline_ms = 1500;
  Start(o);
  const int fd = Connect(port_);
  ASSERT_GE(fd, 0);
  const auto t0 = Clock::now();
  const std::string text = "GET /api/info HTTP/1.1\r\nX: " + std::string(1000, 'a');
  std::string got;
  for (size_t k = 0; k < text.size(); ++k) {
    if (::send(fd, &text[k], 1, MSG_NOSIGNAL) <= 0) break;
    got += ReadAll(fd, 0.05);
    if (!got.empty()) break;
    if (SecondsSince(t0) > 10) break;
  }
  const double t = SecondsSince(t0);
  ::close(fd);
  EXPECT_EQ(StatusOf(got), 408) << got;
  EXPECT_GT(t, 1.2);
  EXPECT_LT(t, 4.0) << "a byte every 50 ms kept the connection " << t << " s";
}

TEST_F(GuardedServer, ConnectionsBeyondTheBoundAreRefusedAtOnce) {
  ServerOptions o;
  o.max_connections = 8;
  Start(o);
  std::vector<int> held;
  for (int i = 0; i < 8; ++i) held.push_back(Connect(port_));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = Clock::now();
  const std::string r = Get("/api/info", host_);
  EXPECT_EQ(StatusOf(r), 503) << r;
  EXPECT_LT(SecondsSince(t0), 1.0);
  for (int fd : held) ::close(fd);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(StatusOf(Get("/api/info", host_)), 200);
}

}  // namespace
}  // namespace vrc::host
