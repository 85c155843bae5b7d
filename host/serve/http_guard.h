// SPDX-License-Identifier: MIT
// The viewer's first line of defence (issue 14), free of sockets so that it
// can be fuzzed: an incremental HTTP/1.1 request reader that frames one
// request (headers and body, plain or chunked) within stated limits, and the
// checks made on it before any handler runs (Host, token, method).
#ifndef VRC_HOST_SERVE_HTTP_GUARD_H_
#define VRC_HOST_SERVE_HTTP_GUARD_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vrc::host::http {

struct Limits {
  size_t max_header_bytes = 16u << 10;  // request line and headers: 431 above
  size_t max_body_bytes = 4u << 20;     // plain and chunked alike: 413 above
  size_t max_headers = 100;             // header lines: 431 above
};

// One request read whole. `normalized` is what the HTTP library is handed:
// the request line, the headers less the framing ones (Content-Length,
// Transfer-Encoding, Expect, Connection), "Content-Length: N" and
// "Connection: close", then the decoded body.
struct Request {
  std::string method, target, version;
  std::vector<std::pair<std::string, std::string>> headers;  // names lowercase
  std::string body;
  // The value of header `name` (lowercase); `count` is set to how many.
  std::string Header(std::string_view name, int* count = nullptr) const;
  std::string Normalized() const;
};

// Feeds bytes as they arrive; a request is refused as soon as the bytes seen
// prove it bad (a Content-Length above the limit is refused before any body).
class RequestReader {
 public:
  enum class State { kNeedMore, kDone, kError };
  explicit RequestReader(const Limits& limits) : limits_(limits) {}
  // Consumes up to n bytes (those after a complete request are ignored).
  State Feed(const char* data, size_t n);
  State state() const { return state_; }
  // After kError: the status to answer (400, 413, 431, 501, 505) and why.
  int error_status() const { return error_status_; }
  const std::string& error() const { return error_; }
  // True once, when the headers asked for "Expect: 100-continue" and a body
  // is still to come: the caller sends "HTTP/1.1 100 Continue" then.
  bool TakeContinue();
  const Request& request() const { return req_; }

 private:
  enum class Phase { kHead, kBody, kChunkSize, kChunkData, kChunkEnd, kTrailer };
  State Fail(int status, const std::string& why);
  State ParseHead();
  State Framing();  // Host and the body's framing, once the headers are read
  State BodyBytes(const char*& p, const char* end);
  State ChunkLine(std::string_view line);

  Limits limits_;
  State state_ = State::kNeedMore;
  Phase phase_ = Phase::kHead;
  int error_status_ = 0;
  std::string error_;
  std::string head_, line_;
  Request req_;
  size_t body_left_ = 0, chunk_left_ = 0, trailer_bytes_ = 0;
  bool continue_pending_ = false;
};

// Who may talk to the viewer.
struct Access {
  int port = 0;                            // the listening port
  std::vector<std::string> allowed_hosts;  // --allowed-host names (any case)
  std::string token;                       // empty: no token needed
};

// The verdict on a framed request before it is routed.
struct Verdict {
  int status = 0;            // 0: pass it on; otherwise answer with this
  std::string message;       // the error, for a JSON body
  std::string location;      // a redirect (303) that drops ?token= from the URL
  std::string set_cookie;    // sent with the redirect
};

// "localhost", a dotted IPv4 address in 127/8 or "::1" (no brackets).
bool IsLoopbackName(const std::string& name);
// Whether a Host header names this server: a loopback address, localhost or
// an allowed name, with the listening port (or none when it is 80).
bool HostAllowed(const std::string& host_header, const Access& access);
// Whether an Origin header value is this server's own: "http://" or
// "https://" and the Host header's value (any case). "null" is not.
bool SameOrigin(const std::string& origin, const std::string& host_header);
// Host, token, method (only GET, HEAD and POST are routed; others get 405),
// and a POST's Origin: one from another site is refused (403) before any
// handler runs; none (curl, scripts) passes.
Verdict Check(const Request& req, const Access& access);
// Whether a Content-Type is JSON: "application/json" (any case), with at
// most a charset parameter, and that one utf-8.
bool IsJsonContentType(std::string_view value);
// Whether `path` has the form of the page's files, "/" or "/NAME.js",
// ".css", ".html" (NAME of a-z, 0-9, _ and -): GET routes, each a file of
// host/serve/web/ or a 404.
bool IsPageFileName(std::string_view path);
// The methods a route answers to ("GET", "POST"), "" for no such route.
const char* RouteMethod(const std::string& path);
// A short printable form of untrusted text: control bytes, bytes >= 0x80
// and backslashes as \xNN, cut at `max` bytes.
std::string Escaped(std::string_view s, size_t max = 80);
// The name of the cookie that carries the token.
inline constexpr const char* kTokenCookie = "vrc_token";

}  // namespace vrc::host::http

#endif  // VRC_HOST_SERVE_HTTP_GUARD_H_
