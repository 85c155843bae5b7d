// SPDX-License-Identifier: MIT
// What the tests of `vrc compare` read off its report and its GTKWave save
// files (compare_test.cc, compare_rc_test.cc).
#ifndef VRC_TESTS_HOST_CLI_COMPARE_UTIL_H_
#define VRC_TESTS_HOST_CLI_COMPARE_UTIL_H_

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace vrc::test {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What a save file's `*ZOOM MARKER A B ...` line and [timestart] say.
struct GtkwView {
  double zoom = 0;
  long long marker = -1, marker_a = -1, start = -1;
};
inline GtkwView ReadGtkwView(const std::string& g) {
  GtkwView v;
  std::istringstream in(g);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("[timestart] ", 0) == 0) v.start = std::stoll(line.substr(12));
    if (line.rfind("*", 0) == 0) {
      std::istringstream f(line.substr(1));
      f >> v.zoom >> v.marker >> v.marker_a;
    }
  }
  return v;
}

// The number after `key` in `text`, or -1.
inline long long NumberAfter(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  return at == std::string::npos ? -1 : std::stoll(text.substr(at + key.size()));
}

// "A 1 Cr 2 Cg 3 Cb 4" after `key` as {A, Cr, Cg, Cb}.
inline std::vector<long long> AccumAfter(const std::string& text, const std::string& key) {
  std::vector<long long> v;
  const size_t at = text.find(key);
  if (at == std::string::npos) return v;
  std::istringstream in(text.substr(at + key.size()));
  std::string name;
  long long x;
  while (v.size() < 4 && in >> name >> x) v.push_back(x);
  return v;
}

// The signal names a save file shows (its trace lines, less aliases and
// ranges), as test::Vcd names them.
inline std::vector<std::string> GtkwSignals(const std::string& g) {
  std::vector<std::string> out;
  std::istringstream in(g);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || std::string("[*@-").find(line[0]) != std::string::npos) continue;
    if (line[0] == '+') line = line.substr(line.find("} ") + 2);
    out.push_back(line.substr(0, line.find('[')));
  }
  return out;
}

}  // namespace vrc::test

#endif  // VRC_TESTS_HOST_CLI_COMPARE_UTIL_H_
