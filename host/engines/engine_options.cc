// SPDX-License-Identifier: MIT
#include "host/engines/engine_options.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/error.h"

namespace vrc::host {

FaultSpec ParseFaultSpec(const std::string& s, const std::string& option) {
  const auto bad = [&](const std::string& why) {
    return Error(option + " '" + s + "': " + why +
                 " (expected KIND:REG:BIT@SAMPLE, e.g. flip:a:3@1000; KIND flip, "
                 "stuck0 or stuck1; REG a, r, g, b, or the improved core's fd, fs, ag, rs, m, or the "
                 "ray-casting core's stop, basis, range, occ, line, entry)");
  };
  const size_t c1 = s.find(':'), c2 = s.find(':', c1 + 1), at = s.find('@');
  if (c1 == std::string::npos || c2 == std::string::npos ||
      at == std::string::npos || at < c2) {
    throw bad("malformed");
  }
  FaultSpec f;
  const std::string kind = s.substr(0, c1), reg = s.substr(c1 + 1, c2 - c1 - 1);
  if (kind == "flip") {
    f.kind = FaultSpec::Kind::kFlip;
  } else if (kind == "stuck0") {
    f.kind = FaultSpec::Kind::kStuck0;
  } else if (kind == "stuck1") {
    f.kind = FaultSpec::Kind::kStuck1;
  } else {
    throw bad("unknown kind '" + kind + "'");
  }
  f.reg = 0;
  for (char c : std::string("argbdsocmTUKOLE")) {
    if (reg == FaultRegName(c)) f.reg = c;
  }
  if (f.reg == 0) throw bad("unknown register '" + reg + "'");
  const std::string bit = s.substr(c2 + 1, at - c2 - 1), sample = s.substr(at + 1);
  const auto digits = [](const std::string& x) {
    return !x.empty() && x.size() <= 18 &&
           x.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(bit) || std::stoi(bit) > (FaultRegIsRaycast(f.reg) ? 161 : kMaxBits)) {
    throw bad("bad bit '" + bit + "'");
  }
  if (!digits(sample)) throw bad("bad sample '" + sample + "'");
  f.bit = std::stoi(bit);
  f.sample = std::stoull(sample);
  return f;
}

std::string FaultSpecString(const FaultSpec& f) {
  const char* kind = f.kind == FaultSpec::Kind::kFlip     ? "flip"
                     : f.kind == FaultSpec::Kind::kStuck0 ? "stuck0"
                                                          : "stuck1";
  return std::string(kind) + ":" + FaultRegName(f.reg) + ":" + std::to_string(f.bit) + "@" +
         std::to_string(f.sample);
}

const char* FaultRegName(char reg) {
  switch (reg) {
    case 'a': return "a";
    case 'r': return "r";
    case 'g': return "g";
    case 'b': return "b";
    case 'd': return "fd";
    case 's': return "fs";
    case 'o': return "ag";
    case 'c': return "rs";
    case 'm': return "m";
    case 'T': return "stop";
    case 'U': return "basis";
    case 'K': return "range";
    case 'O': return "occ";
    case 'L': return "line";
    case 'E': return "entry";
    default: return "?";
  }
}

FaultSpec RandomFault(uint64_t seed, int bits, uint64_t samples) {
  // splitmix64: the same fault for the same seed on every platform.
  uint64_t x = seed;
  const auto next = [&x]() {
    uint64_t z = (x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  FaultSpec f;
  f.kind = static_cast<FaultSpec::Kind>(next() % 3);
  f.reg = "argb"[next() % 4];
  f.bit = static_cast<int>(next() % static_cast<uint64_t>(std::max(1, bits - 2)));
  f.sample = samples ? next() % samples : 0;
  return f;
}

TraceWindow ParseTraceWindow(const std::string& s, const std::string& option) {
  unsigned u0, u1, v0, v1;
  char extra;
  if (std::sscanf(s.c_str(), "%u:%u,%u:%u%c", &u0, &u1, &v0, &v1, &extra) != 4 ||
      u0 > u1 || v0 > v1) {
    throw Error(option + " '" + s + "': expected u0:u1,v0:v1 with u0 <= u1, v0 <= v1");
  }
  TraceWindow w;
  w.on = true;
  w.u0 = u0;
  w.u1 = u1 + 1;
  w.v0 = v0;
  w.v1 = v1 + 1;
  return w;
}

std::string WidthList(const std::vector<int>& widths) {
  std::string s;
  for (int b : widths) s += (s.empty() ? "" : ", ") + std::to_string(b);
  return s.empty() ? "none" : s;
}

}  // namespace vrc::host
