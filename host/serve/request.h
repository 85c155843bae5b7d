// SPDX-License-Identifier: MIT
// The viewer's request reading: typed, range-checked fields of a JSON body
// and of a GET's query, each error an HttpError naming the parameter and
// its value.
#ifndef VRC_HOST_SERVE_REQUEST_H_
#define VRC_HOST_SERVE_REQUEST_H_

#include <httplib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "host/core/error.h"

namespace vrc::host::serve {

using json = nlohmann::json;

// An HTTP failure with its status; 400s name the parameter and its value.
class HttpError : public Error {
 public:
  HttpError(int status, const std::string& message, std::string param = "",
            std::string value = "")
      : Error(message),
        status_(status),
        param_(std::move(param)),
        value_(std::move(value)) {}
  int status() const { return status_; }
  const std::string& param() const { return param_; }
  const std::string& value() const { return value_; }

 private:
  int status_;
  std::string param_, value_;
};

// A short printable form of a request value for error messages.
std::string Shown(const std::string& s);

// "parameter 'PARAM' 'VALUE': WHAT", status 400.
HttpError ParamError(const std::string& param, const std::string& value,
                     const std::string& what);

// A JSON value as text: a string as itself, anything else dumped.
std::string Dumped(const json& j);

// The shortest %g form of `x` that reads back as `x` ("12.3", not
// "12.300000000000001"): a number in a `cli` line.
std::string Shortest(double x);

// The fields of one JSON object: typed, range-checked getters that remember
// which keys were read, so that an unknown key is an error too.
class Fields {
 public:
  Fields(const json& j, std::string prefix)
      : j_(j), prefix_(std::move(prefix)) {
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
    if (!v->is_string())
      throw ParamError(Name(key), v->dump(), "expected a string");
    const std::string s = v->get<std::string>();
    if (s.size() > 4096)
      throw ParamError(Name(key), s, "longer than 4096 bytes");
    return s;
  }

  // One of `choices`.
  std::string Choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& choices) {
    const std::string s = String(key, def);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string list;
      for (size_t i = 0; i < choices.size(); ++i) {
        list +=
            (i ? (i + 1 == choices.size() ? " or " : ", ") : "") + choices[i];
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
      throw ParamError(
          Name(key), v->dump(),
          "must be " + std::to_string(lo) + " .. " + std::to_string(hi));
    }
    return x;
  }

  double Number(const std::string& key, double def, double lo, double hi,
                bool open_lo = false) {
    const json* v = Get(key);
    if (!v) return def;
    if (!v->is_number())
      throw ParamError(Name(key), v->dump(), "expected a number");
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (open_lo && x == lo)) {
      char range[96];
      std::snprintf(range, sizeof range, "must be in %s%g, %g]",
                    open_lo ? "(" : "[", lo, hi);
      throw ParamError(Name(key), v->dump(), range);
    }
    return x;
  }

  // Number() of a field that must be there.
  double RequiredNumber(const std::string& key, double lo, double hi) {
    if (!Get(key)) throw ParamError(Name(key), "", "required");
    return Number(key, 0, lo, hi);
  }

  bool Bool(const std::string& key, bool def) {
    const json* v = Get(key);
    if (!v) return def;
    if (!v->is_boolean())
      throw ParamError(Name(key), v->dump(), "expected true or false");
    return v->get<bool>();
  }

  // Numbers in [lo, hi], exactly `n` of them.
  std::vector<double> Numbers(const std::string& key, size_t n, double lo,
                              double hi) {
    const json* v = Get(key);
    if (!v) return {};
    if (!v->is_array() || v->size() != n) {
      throw ParamError(
          Name(key), v->dump(),
          "expected an array of " + std::to_string(n) + " numbers");
    }
    std::vector<double> out;
    for (const json& e : *v) {
      if (!e.is_number() || !std::isfinite(e.get<double>()) ||
          e.get<double>() < lo || e.get<double>() > hi) {
        char range[96];
        std::snprintf(range, sizeof range,
                      "each value must be a number in [%g, %g]", lo, hi);
        throw ParamError(Name(key), v->dump(), range);
      }
      out.push_back(e.get<double>());
    }
    return out;
  }

  void CheckNoOthers() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!used_.count(it.key())) {
        throw ParamError(Name(it.key()), Dumped(it.value()),
                         "unknown parameter");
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
      throw ParamError(
          k, v, "must be " + std::to_string(lo) + " .. " + std::to_string(hi));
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

// The body of a POST as JSON; refuses JSON nested deeper than 32 levels
// before parsing it.
json ParseBody(const httplib::Request& req);

}  // namespace vrc::host::serve

#endif  // VRC_HOST_SERVE_REQUEST_H_
