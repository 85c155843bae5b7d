// SPDX-License-Identifier: MIT
#include "host/serve/http_guard.h"
#include "host/core/strings.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>

namespace vrc::host::http {

namespace {
// The headers Request::Normalized drops (it frames the request itself).
bool IsFramingHeader(const std::string& k) {
  return k == "content-length" || k == "transfer-encoding" || k == "expect" ||
         k == "connection" || k == "keep-alive" || k == "te" || k == "trailer";
}
// What Request::Normalized adds: "Content-Length: N" and "Connection: close".
constexpr size_t kAddedHeaders = 2;
constexpr size_t kAddedHeaderBytes = sizeof("Content-Length: 18446744073709551615\r\n") - 1 +
                                     sizeof("Connection: close\r\n\r\n") - 1;
}  // namespace

namespace {

bool IsTokenChar(unsigned char c) {
  return std::isalnum(c) || std::strchr("!#$%&'*+-.^_`|~", c) != nullptr;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool AllDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return c >= '0' && c <= '9';
  });
}

// Header field values: visible ASCII, spaces and tabs, and bytes >= 0x80.
bool ValidValue(std::string_view v) {
  return std::none_of(v.begin(), v.end(), [](char ch) {
    const unsigned char c = static_cast<unsigned char>(ch);
    return (c < 0x20 && c != '\t') || c == 0x7f;
  });
}

// Constant-time comparison of a secret.
bool SameSecret(const std::string& a, const std::string& b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (size_t i = 0; i < a.size(); ++i) {
    diff |= static_cast<unsigned char>(a[i]) ^
            static_cast<unsigned char>(i < b.size() ? b[i] : 0);
  }
  return diff == 0;
}

}  // namespace

std::string Request::Header(std::string_view name, int* count) const {
  std::string v;
  int n = 0;
  for (const auto& [k, value] : headers) {
    if (k == name) {
      if (n++ == 0) v = value;
    }
  }
  if (count) *count = n;
  return v;
}

std::string Request::Normalized() const {
  std::string out = method + " " + target + " " + version + "\r\n";
  for (const auto& [k, v] : headers) {
    if (IsFramingHeader(k)) continue;
    out += k + ": " + v + "\r\n";
  }
  if (!body.empty() || method == "POST") {
    out += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  }
  out += "Connection: close\r\n\r\n";
  out += body;
  return out;
}

RequestReader::State RequestReader::Fail(int status, const std::string& why) {
  state_ = State::kError;
  error_status_ = status;
  error_ = why;
  return state_;
}

bool RequestReader::TakeContinue() {
  const bool c = continue_pending_;
  continue_pending_ = false;
  return c;
}

RequestReader::State RequestReader::Feed(const char* data, size_t n) {
  const char* p = data;
  const char* end = data + n;
  while (p < end && state_ == State::kNeedMore) {
    if (phase_ == Phase::kHead) {
      // Take bytes up to the blank line that ends the headers.
      const size_t room = limits_.max_header_bytes - head_.size();
      const size_t take = std::min(static_cast<size_t>(end - p), room + 1);
      const size_t old = head_.size();
      head_.append(p, take);
      const size_t from = old >= 3 ? old - 3 : 0;
      const size_t blank = head_.find("\r\n\r\n", from);
      if (blank == std::string::npos) {
        if (head_.size() > limits_.max_header_bytes) {
          return Fail(431, "request headers longer than " +
                               std::to_string(limits_.max_header_bytes) + " bytes");
        }
        p += take;
        continue;
      }
      p += blank + 4 - old;
      head_.resize(blank + 2);
      if (ParseHead() != State::kNeedMore) return state_;
      continue;
    }
    if (BodyBytes(p, end) != State::kNeedMore) return state_;
  }
  return state_;
}

RequestReader::State RequestReader::ParseHead() {
  // The request line.
  size_t eol = head_.find("\r\n");
  const std::string_view all(head_);
  const std::string_view line = all.substr(0, eol);
  const size_t s1 = line.find(' ');
  const size_t s2 = s1 == std::string_view::npos ? s1 : line.find(' ', s1 + 1);
  if (s2 == std::string_view::npos || line.find(' ', s2 + 1) != std::string_view::npos) {
    return Fail(400, "malformed request line");
  }
  req_.method = std::string(line.substr(0, s1));
  req_.target = std::string(line.substr(s1 + 1, s2 - s1 - 1));
  req_.version = std::string(line.substr(s2 + 1));
  if (req_.method.empty() || req_.method.size() > 16 ||
      !std::all_of(req_.method.begin(), req_.method.end(),
                   [](char c) { return IsTokenChar(static_cast<unsigned char>(c)); })) {
    return Fail(400, "malformed method");
  }
  if (req_.target.empty() || req_.target[0] != '/' ||
      std::any_of(req_.target.begin(), req_.target.end(), [](char ch) {
        const unsigned char c = static_cast<unsigned char>(ch);
        return c <= 0x20 || c >= 0x7f;
      })) {
    return Fail(400, "malformed request target");
  }
  if (req_.version != "HTTP/1.1" && req_.version != "HTTP/1.0") {
    return req_.version.rfind("HTTP/", 0) == 0 ? Fail(505, "HTTP version not supported")
                                               : Fail(400, "malformed HTTP version");
  }
  // The header fields.
  size_t pos = eol + 2;
  while (pos < head_.size()) {
    eol = head_.find("\r\n", pos);
    const std::string_view h = all.substr(pos, eol - pos);
    pos = eol + 2;
    // Memory stays bounded; the exact count is checked below.
    if (req_.headers.size() >= limits_.max_headers + kAddedHeaders) {
      return Fail(431, "more than " + std::to_string(limits_.max_headers - kAddedHeaders) +
                           " headers");
    }
    const size_t colon = h.find(':');
    if (colon == 0 || colon == std::string_view::npos ||
        !std::all_of(h.begin(), h.begin() + static_cast<long>(colon),
                     [](char c) { return IsTokenChar(static_cast<unsigned char>(c)); })) {
      return Fail(400, "malformed header line");  // obs-fold and "Name :" too
    }
    const std::string_view value = Trim(h.substr(colon + 1));
    if (!ValidValue(value)) return Fail(400, "control character in a header");
    req_.headers.emplace_back(Lower(h.substr(0, colon)), std::string(value));
  }
  // The normalized form (what the HTTP library reads) keeps the headers
  // that are not framing and adds up to two, Content-Length and Connection;
  // it must stay within the same limits, so that it reads back as it is
  // (and, normalized again, is the same): at most max_headers - 2 kept
  // headers, and its head, "name: value" a line (a space where the request
  // may have had none) plus the two added lines, within max_header_bytes.
  size_t kept = 0;
  size_t normalized = req_.method.size() + req_.target.size() + req_.version.size() + 4 +
                      kAddedHeaderBytes;
  for (const auto& [k, v] : req_.headers) {
    if (IsFramingHeader(k)) continue;
    ++kept;
    normalized += k.size() + v.size() + 4;
  }
  if (kept + kAddedHeaders > limits_.max_headers) {
    return Fail(431, "more than " + std::to_string(limits_.max_headers - kAddedHeaders) +
                         " headers");
  }
  if (normalized > limits_.max_header_bytes) {
    return Fail(431, "request headers longer than " +
                         std::to_string(limits_.max_header_bytes) + " bytes");
  }
  return Framing();
}

RequestReader::State RequestReader::Framing() {
  int hosts = 0;
  req_.Header("host", &hosts);
  if (hosts != 1 && req_.version == "HTTP/1.1") {
    return Fail(400, hosts == 0 ? "no Host header" : "more than one Host header");
  }
  int lengths = 0, encodings = 0;
  const std::string length = req_.Header("content-length", &lengths);
  const std::string encoding = Lower(req_.Header("transfer-encoding", &encodings));
  if (encodings > 0) {
    if (lengths > 0) return Fail(400, "both Content-Length and Transfer-Encoding");
    if (encodings > 1 || encoding != "chunked") {
      return Fail(501, "Transfer-Encoding other than chunked");
    }
    phase_ = Phase::kChunkSize;
  } else if (lengths > 0) {
    if (lengths > 1 || !AllDigits(length) || length.size() > 18) {
      return Fail(400, "malformed Content-Length");
    }
    const unsigned long long n = std::stoull(length);
    if (n > limits_.max_body_bytes) {
      return Fail(413, "request body of " + length + " bytes is above the limit of " +
                           std::to_string(limits_.max_body_bytes));
    }
    body_left_ = static_cast<size_t>(n);
    phase_ = Phase::kBody;
    if (body_left_ == 0) state_ = State::kDone;
  } else {
    state_ = State::kDone;
  }
  if (state_ == State::kNeedMore && Lower(req_.Header("expect")) == "100-continue") {
    continue_pending_ = true;
  }
  return state_;
}

RequestReader::State RequestReader::BodyBytes(const char*& p, const char* end) {
  const size_t avail = static_cast<size_t>(end - p);
  switch (phase_) {
    case Phase::kBody: {
      const size_t take = std::min(avail, body_left_);
      req_.body.append(p, take);
      p += take;
      body_left_ -= take;
      if (body_left_ == 0) state_ = State::kDone;
      return state_;
    }
    case Phase::kChunkData: {
      const size_t take = std::min(avail, chunk_left_);
      req_.body.append(p, take);
      p += take;
      chunk_left_ -= take;
      if (chunk_left_ == 0) phase_ = Phase::kChunkEnd;
      return state_;
    }
    default:
      break;
  }
  // Line-based parts: chunk sizes, the CRLF after data, the trailer.
  while (p < end) {
    const char c = *p++;
    line_ += c;
    if (line_.size() > 1024) return Fail(400, "chunk line longer than 1024 bytes");
    if (c != '\n') continue;
    if (line_.size() < 2 || line_[line_.size() - 2] != '\r') {
      return Fail(400, "bare LF in chunked body");
    }
    const std::string line = line_.substr(0, line_.size() - 2);
    line_.clear();
    return ChunkLine(line);
  }
  return state_;
}

RequestReader::State RequestReader::ChunkLine(std::string_view line) {
  if (phase_ == Phase::kChunkEnd) {
    if (!line.empty()) return Fail(400, "chunk data longer than its size");
    phase_ = Phase::kChunkSize;
    return state_;
  }
  if (phase_ == Phase::kTrailer) {
    if (line.empty()) {
      state_ = State::kDone;
      return state_;
    }
    trailer_bytes_ += line.size();
    if (trailer_bytes_ > limits_.max_header_bytes) return Fail(431, "trailer too long");
    return state_;  // trailer fields are read and dropped
  }
  const std::string_view size = Trim(line.substr(0, line.find(';')));
  if (size.empty() || size.size() > 8 ||
      !std::all_of(size.begin(), size.end(),
                   [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); })) {
    return Fail(400, "malformed chunk size");
  }
  const size_t n = std::stoul(std::string(size), nullptr, 16);
  if (n > limits_.max_body_bytes - req_.body.size()) {
    return Fail(413, "chunked request body above the limit of " +
                         std::to_string(limits_.max_body_bytes) + " bytes");
  }
  chunk_left_ = n;
  phase_ = n == 0 ? Phase::kTrailer : Phase::kChunkData;
  return state_;
}

bool IsLoopbackName(const std::string& name) {
  if (Lower(name) == "localhost" || name == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, name.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

bool HostAllowed(const std::string& header, const Access& access) {
  std::string name, port;
  if (!header.empty() && header[0] == '[') {
    const size_t e = header.find(']');
    if (e == std::string::npos) return false;
    name = header.substr(1, e - 1);
    if (e + 1 < header.size()) {
      if (header[e + 1] != ':') return false;
      port = header.substr(e + 2);
    }
    if (name != "::1") return false;  // the only IPv6 name served
  } else {
    const size_t c = header.find(':');
    name = header.substr(0, c);
    if (c != std::string::npos) port = header.substr(c + 1);
    if (name.empty()) return false;
  }
  if (port.empty()) {
    if (header.find(':') != std::string::npos && header[0] != '[') return false;
    if (access.port != 80) return false;
  } else if (!AllDigits(port) || port.size() > 5 || std::stoi(port) != access.port) {
    return false;
  }
  if (IsLoopbackName(name)) return true;
  const std::string lower = Lower(name);
  return std::any_of(access.allowed_hosts.begin(), access.allowed_hosts.end(),
                     [&](const std::string& h) { return Lower(h) == lower; });
}

bool IsPageFileName(std::string_view path) {
  if (path == "/") return true;
  if (path.size() < 2 || path[0] != '/') return false;
  const size_t dot = path.rfind('.');
  if (dot == std::string_view::npos || dot < 2) return false;
  for (char c : path.substr(1, dot - 1)) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!std::islower(u) && !std::isdigit(u) && c != '_' && c != '-') return false;
  }
  const std::string_view ext = path.substr(dot);
  return ext == ".js" || ext == ".css" || ext == ".html";
}

const char* RouteMethod(const std::string& path) {
  static const char* const kPost[] = {"/api/session", "/api/map", "/api/map/save", "/api/render",
                                      "/api/compare", "/api/analysis",
                                      "/api/job/cancel"};
  static const char* const kGet[] = {"/api/info", "/api/files", "/api/volume",
                                     "/api/histogram", "/api/job", "/api/job/image",
                                     "/api/job/accum"};
  for (const char* p : kPost) {
    if (path == p) return "POST";
  }
  for (const char* p : kGet) {
    if (path == p) return "GET";
  }
  return IsPageFileName(path) ? "GET" : "";
}

namespace {

// The token given in the URL (?token=...), and the target without it.
bool TakeUrlToken(const std::string& target, std::string* token, std::string* rest) {
  const size_t q = target.find('?');
  if (q == std::string::npos) return false;
  std::string kept;
  bool found = false;
  size_t pos = q + 1;
  while (pos <= target.size()) {
    size_t amp = target.find('&', pos);
    if (amp == std::string::npos) amp = target.size();
    const std::string part = target.substr(pos, amp - pos);
    if (part.rfind("token=", 0) == 0) {
      *token = part.substr(6);
      found = true;
    } else if (!part.empty()) {
      kept += (kept.empty() ? "" : "&") + part;
    }
    pos = amp + 1;
  }
  *rest = target.substr(0, q) + (kept.empty() ? "" : "?" + kept);
  return found;
}

std::string CookieToken(const std::string& cookies) {
  const std::string key = std::string(kTokenCookie) + "=";
  size_t pos = 0;
  while (pos < cookies.size()) {
    size_t end = cookies.find(';', pos);
    if (end == std::string::npos) end = cookies.size();
    const std::string_view c = Trim(std::string_view(cookies).substr(pos, end - pos));
    if (c.substr(0, key.size()) == key) return std::string(c.substr(key.size()));
    pos = end + 1;
  }
  return "";
}

}  // namespace

Verdict Check(const Request& req, const Access& access) {
  Verdict v;
  const std::string host = req.Header("host");
  if (access.token.empty()) {
    if (!HostAllowed(host, access)) {
      v.status = 403;
      v.message = "Host header '" + Escaped(host) +
                  "' refused: vrc serve answers to localhost, 127.0.0.1 and [::1] "
                  "on port " + std::to_string(access.port) +
                  (access.allowed_hosts.empty() ? "" : " and its --allowed-host names");
      return v;
    }
  } else {
    std::string url_token, rest;
    if (TakeUrlToken(req.target, &url_token, &rest)) {
      if (!SameSecret(url_token, access.token)) {
        v.status = 403;
        v.message = "wrong token";
        return v;
      }
      v.status = 303;
      v.location = rest;
      v.set_cookie = std::string(kTokenCookie) + "=" + access.token +
                     "; Path=/; HttpOnly; SameSite=Strict";
      return v;
    }
    const std::string given = !req.Header("x-vrc-token").empty()
                                  ? req.Header("x-vrc-token")
                                  : CookieToken(req.Header("cookie"));
    if (!SameSecret(given, access.token)) {
      v.status = 403;
      v.message = "this server needs its token: open the address it printed at start "
                  "(?token=...) or send the X-Vrc-Token header";
      return v;
    }
  }
  if (req.method != "GET" && req.method != "HEAD" && req.method != "POST") {
    v.status = 405;
    v.message = "method '" + Escaped(req.method) + "' not allowed";
    return v;
  }
  // A page elsewhere may make a browser send a POST here (a form, a
  // fetch without reading the answer): only this server's own page may.
  int origins = 0;
  const std::string origin = req.Header("origin", &origins);
  if (req.method == "POST" && origins > 0 && (origins > 1 || !SameOrigin(origin, host))) {
    v.status = 403;
    v.message = "header 'Origin' '" + Escaped(origin) +
                "': refused; a request that changes state must come from this "
                "server's own page (or without an Origin)";
  }
  return v;
}

bool SameOrigin(const std::string& origin, const std::string& host_header) {
  if (host_header.empty()) return false;
  const std::string o = Lower(origin), h = Lower(host_header);
  return o == "http://" + h || o == "https://" + h;
}

bool IsJsonContentType(std::string_view value) {
  const size_t semi = value.find(';');
  if (Lower(Trim(value.substr(0, semi))) != "application/json") return false;
  if (semi == std::string_view::npos) return true;
  const std::string_view param = Trim(value.substr(semi + 1));
  if (param.find(';') != std::string_view::npos) return false;  // one at most
  const size_t eq = param.find('=');
  if (eq == std::string_view::npos || Lower(Trim(param.substr(0, eq))) != "charset") {
    return false;
  }
  std::string_view cs = Trim(param.substr(eq + 1));
  if (cs.size() >= 2 && cs.front() == '"' && cs.back() == '"') cs = cs.substr(1, cs.size() - 2);
  return Lower(cs) == "utf-8";
}

std::string Escaped(std::string_view s, size_t max) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() >= max) {
      out += "...";
      break;
    }
    if (c < 0x20 || c >= 0x7f || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace vrc::host::http
