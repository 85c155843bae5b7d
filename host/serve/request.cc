// SPDX-License-Identifier: MIT
#include "host/serve/request.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace vrc::host::serve {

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
  return HttpError(400,
                   "parameter '" + param + "' '" + Shown(value) + "': " + what,
                   param, Shown(value));
}

std::string Dumped(const json& j) {
  return j.is_string() ? j.get<std::string>() : j.dump();
}

// JSON nested deeper than this is refused before it is parsed.
constexpr int kMaxJsonDepth = 32;

json ParseBody(const httplib::Request& req) {
  const std::string& b = req.body;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : b) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        throw HttpError(400,
                        "body: JSON nested deeper than " +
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
    throw HttpError(400, std::string("body: invalid JSON: ") + e.what(),
                    "body");
  }
}

std::string Shortest(double x) {
  char buf[64];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

}  // namespace vrc::host::serve
