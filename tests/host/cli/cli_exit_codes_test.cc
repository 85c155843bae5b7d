// SPDX-License-Identifier: MIT
// Every option that takes a value, of every command, given malformed values
// (issue 27 item 9, docs/CLI.md "Exit codes"): exit 2, exactly one line on
// stderr naming the option, no file written. The commands and options are
// read from `vrc --help` and `vrc COMMAND --help`, so a new command needs a
// line in kBase and a new option a row in kAccepts (the probe values it
// takes), or this test fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc {
namespace {

namespace fs = std::filesystem;

// The values every option is given: not a number, negative, a word, a
// number beyond double, empty, beyond 64 bits.
const std::vector<std::string> kProbes = {"nan", "-1", "x", "1e999", "", "99999999999999999999"};

// A command line that runs (exit 0) with the fixtures: F/ is their folder,
// outputs are written in the current folder (a fresh one a probe).
const std::map<std::string, std::string> kBase = {
    {"generate sphere", "--size 8 -o out.vdt"},
    {"generate onion", "--size 8 -o out.vdt"},
    {"generate marschner-lobb", "--size 8 -o out.vdt"},
    {"generate blobs", "--size 8 -o out.vdt"},
    {"new", "--dims 4,4,4 -o out.vdt"},
    {"import", "F/v.nrrd -o out.vdt"},
    {"import raw", "F/r.raw --dims 4,4,4 --type u8 -o out.vdt"},
    {"info", "F/v.vdt"},
    {"map preset", "gray --voxel-bits 8 -o out.vmt"},
    {"map from-csv", "F/m.csv --voxel-bits 8 -o out.vmt"},
    {"map to-csv", "F/m.vmt -o out.csv"},
    {"map edit", "F/m.vmt --component r --points 0:0,255:255 -o out.vmt"},
    {"map show", "F/m.vmt -o out.png"},
    {"histogram", "F/v.vdt -o out.png"},
    {"sheet", "F/p.png F/p.png -o out.png"},
    {"render", "F/v.vdt --map F/m16.vmt -o out.png"},
    {"orbit", "F/v.vdt --map F/m16.vmt --frames 2 -o frames"},
    {"compare", "F/v.vdt --map F/m16.vmt"},
    {"analyze", "F/v.vdt --map F/m16.vmt -o out.png"},
    {"bench", "--size 8 --runs 1 --batch-ms 0 --quick --no-rtl --no-data --no-views --out bench"},
    {"serve", "--root F/ --port 0"},
    {"export", "F/v.vdt -o out.nrrd"},
    {"regress", "--volumes sphere:8 --engines software --out res"},
};

// Where an option needs another command line to matter.
struct Override {
  const char* cmd;
  const char* option;
  const char* base;
};
const Override kOverrides[] = {
    {"generate sphere", "--dims", "-o out.vdt"},  // --dims excludes --size
    {"generate onion", "--dims", "-o out.vdt"},
    {"generate marschner-lobb", "--dims", "-o out.vdt"},
    {"generate blobs", "--dims", "-o out.vdt"},
    {"map preset", "--window", "gray --from F/v.vdt -o out.vmt"},  // with --from only
    {"map preset", "--percentiles", "gray --from F/v.vdt -o out.vmt"},
    {"sheet", "--map", "F/v.vdt --qualities 8 -o out.png"},  // a volume rendered
    {"sheet", "--qualities", "F/v.vdt --map F/m16.vmt -o out.png"},
    {"sheet", "--dir", "F/v.vdt --map F/m16.vmt --qualities 8 -o out.png"},
    {"sheet", "--view", "F/v.vdt --map F/m16.vmt --qualities 8 -o out.png"},
    {"sheet", "--rounding", "F/v.vdt --map F/m16.vmt --qualities 8 -o out.png"},
    {"sheet", "--finish", "F/v.vdt --map F/m16.vmt --qualities 8 -o out.png"},
};

// The probe values an option takes ("*": all of them, a file name or free
// text; "" alone: the empty value, taken as the option left out), and
// nothing for an option that takes none. "*" in the command: every command.
// A missing input file named by the option is a bad file (exit 1), also a
// value it takes here.
struct Accepts {
  const char* cmd;
  const char* option;
  std::set<std::string> values;
};
const std::set<std::string> kAll(kProbes.begin(), kProbes.end());
const std::set<std::string> kNone;
const std::set<std::string> kEmpty = {""};
const Accepts kAccepts[] = {
    // Output files and folders: any name.
    {"*", "-o,--output", {"nan", "-1", "x", "1e999", "99999999999999999999"}},
    {"orbit", "--accum-dir", kAll},
    {"compare", "--trace-dir", kAll},
    {"compare", "--junit", kAll},
    {"bench", "--out", kAll},
    {"regress", "--out", {"nan", "-1", "x", "1e999", "99999999999999999999"}},
    // Input files and folders: a missing one is a bad file (1; compare: 2).
    {"*", "--map", kAll},
    {"map preset", "--from", kAll},
    {"bench", "--data-dir", kAll},
    {"serve", "--root", kAll},
    {"regress", "--volumes", kAll},
    {"regress", "--maps", kAll},
    // Free text.
    {"sheet", "--title", kAll},
    {"sheet", "--captions", kEmpty},
    {"serve", "--allowed-host", {"nan", "-1", "x", "1e999", "99999999999999999999"}},
    // "" is the option left out.
    {"generate onion", "--values", kEmpty},
    {"map preset", "--window", kEmpty},
    {"map preset", "--percentiles", kEmpty},
    {"sheet", "--qualities", kEmpty},
    {"*", "--view", kEmpty},
    {"*", "--basis", kEmpty},
    {"*", "--bbox", kEmpty},
    {"*", "--background", kEmpty},
    {"*", "--quality", kEmpty},
    {"render", "--accum-out", kEmpty},
    {"render", "--trace", kEmpty},
    {"render", "--trace-window", kEmpty},
    {"render", "--center", kEmpty},
    {"compare", "--inject-fault", kEmpty},  // a seeded random fault: differs (1)
    // -1: a random seed; an elevation of -1 degrees.
    {"*", "--seed", {"-1"}},
    {"orbit", "--el", {"-1"}},
    // Every other option of every command: no probe value is valid.
    {"generate *", "--size", kNone}, {"generate *", "--dims", kNone},
    {"generate *", "--bits", kNone}, {"generate *", "--radius", kNone},
    {"generate sphere", "--inside", kNone}, {"generate sphere", "--outside", kNone},
    {"generate onion", "--shells", kNone}, {"generate onion", "--outside", kNone},
    {"generate marschner-lobb", "--fm", kNone}, {"generate marschner-lobb", "--alpha", kNone},
    {"generate blobs", "--count", kNone}, {"generate blobs", "--noise", kNone},
    {"new", "--dims", kNone}, {"new", "--bits", kNone},
    {"import", "--bits", kNone},
    {"import raw", "--dims", kNone}, {"import raw", "--type", kNone},
    {"import raw", "--endian", kNone}, {"import raw", "--header", kNone},
    {"import raw", "--order", kNone}, {"import raw", "--bits", kNone},
    {"import raw", "--spacing", kNone}, {"import raw", "--origin", kNone},
    {"map *", "--bits", kNone}, {"map edit", "--component", kNone},
    {"map edit", "--points", kNone},
    {"*", "--width", kNone}, {"*", "--height", kNone},
    {"histogram", "--bins", kNone},
    {"sheet", "--columns", kNone}, {"sheet", "--scale", kNone},
    {"*", "--dir", kNone}, {"*", "--rounding", kNone}, {"*", "--finish", kNone},
    {"*", "--engine", kNone}, {"*", "--core", kNone}, {"*", "--board", kNone},
    {"*", "--bits", kNone}, {"*", "--threads", kNone}, {"*", "--ert-threshold", kNone},
    {"*", "--scale", kNone}, {"*", "--max-pixels", kNone}, {"*", "--filter", kNone},
    {"*", "--inject-fault", kNone},
    {"orbit", "--frames", kNone}, {"orbit", "--fps", kNone},
    {"analyze", "--min-bits", kNone}, {"analyze", "--max-bits", kNone},
    {"bench", "--size", kNone}, {"bench", "--runs", kNone}, {"bench", "--batch-ms", kNone},
    {"bench", "--view-size", kNone}, {"bench", "--fresh-processes", kNone},
    {"serve", "--port", kNone}, {"serve", "--host", kNone}, {"serve", "--max-jobs", kNone},
    {"regress", "--engines", kNone}, {"regress", "--cores", kNone},
    {"regress", "--roundings", kNone}, {"regress", "--dirs", kNone},
    {"regress", "--views", kNone}, {"regress", "--faults", kNone},
    // A volume's resolution (--bits there is its deprecated spelling).
    {"generate *", "--voxel-bits", kNone}, {"new", "--voxel-bits", kNone},
    {"import", "--voxel-bits", kNone}, {"import raw", "--voxel-bits", kNone},
    {"map *", "--voxel-bits", kNone},
    // World-space views and picture sizes.
    {"*", "--up", kNone}, {"*", "--spacing", kNone}, {"*", "--size", kNone},
    {"*", "--step", kNone},
    // Shading and the modes (docs/DATAPATH.md "Shading"): "" is the option
    // left out; every other probe is refused.
    {"*", "--light", kEmpty}, {"*", "--material", kEmpty},
    {"*", "--gradient-opacity", kEmpty}, {"*", "--mode", kEmpty},
    {"render", "--values-out", kEmpty},
    {"regress", "--shades", kNone}, {"regress", "--modes", kNone},
    {"regress", "--skips", kNone}, {"regress", "--terminations", kNone},
    // The volume whose values --points are in: an input file.
    {"map edit", "--from", kAll},
};

bool CmdMatches(const std::string& pattern, const std::string& cmd) {
  if (pattern == "*" || pattern == cmd) return true;
  const size_t star = pattern.find(" *");
  return star != std::string::npos && star + 2 == pattern.size() &&
         cmd.rfind(pattern.substr(0, star + 1), 0) == 0;
}

// The row of `option` of `cmd`: the command's own first, then a pattern's.
const Accepts* RowOf(const std::string& cmd, const std::string& option) {
  const Accepts* found = nullptr;
  for (const Accepts& a : kAccepts) {
    if (a.option != option || !CmdMatches(a.cmd, cmd)) continue;
    if (a.cmd == cmd) return &a;
    if (!found) found = &a;
  }
  return found;
}

struct Help {
  std::vector<std::string> subcommands;
  std::vector<std::string> options;  // "-o,--output", "--size": those that take a value
};

// CLI11's help: sections "Options:", "Subcommands:"; an option line is
// "  NAMES TYPE..." with the type an upper-case word one space after the
// names ("--size UINT Excludes: --dims", "-o,--output TEXT REQUIRED"); a
// flag has none: its description comes two spaces or more after its names.
Help ParseHelp(const std::string& text) {
  Help h;
  std::istringstream in(text);
  std::string line, section;
  const std::regex option(R"(^  (-[^ ]+)(.*)$)");
  const std::regex sub(R"(^  ([a-z][a-z-]*)( .*)?$)");
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ') {
      section = line;
      continue;
    }
    std::smatch m;
    if (section == "Options:" && std::regex_match(line, m, option)) {
      const std::string rest = m[2];
      const bool takes_value = rest.size() >= 2 && rest[0] == ' ' &&
                               std::isupper(static_cast<unsigned char>(rest[1]));
      if (takes_value && m[1] != "-h,--help") h.options.push_back(m[1]);
    } else if (section == "Subcommands:" && std::regex_match(line, m, sub)) {
      h.subcommands.push_back(m[1]);
    }
  }
  return h;
}

std::string HelpOf(const std::string& cmd, const std::string& tmp) {
  const test::CliResult r = test::RunVrc(cmd + (cmd.empty() ? "" : " ") + "--help", tmp);
  EXPECT_EQ(r.code, 0) << "vrc " << cmd << " --help: " << r.err;
  return r.out;
}

// Every command that has options of its own: "import" and "import raw",
// "map preset" (not "map", which only has subcommands).
void Leaves(const std::string& cmd, const std::string& tmp, std::vector<std::string>* out) {
  const Help h = ParseHelp(HelpOf(cmd, tmp));
  if (!cmd.empty() && (h.subcommands.empty() || !h.options.empty() || cmd == "import")) {
    out->push_back(cmd);
  }
  for (const std::string& s : h.subcommands) Leaves(cmd.empty() ? s : cmd + " " + s, tmp, out);
}

std::vector<std::string> Words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

std::vector<std::string> NamesOf(const std::string& option) {
  std::vector<std::string> n;
  std::stringstream in(option);
  for (std::string t; std::getline(in, t, ',');) n.push_back(t);
  return n;
}

class ExitCodes : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    fixtures_ = new test::TempDir;
    const std::string f = fixtures_->path();
    for (const std::string& args :
         {"generate sphere --size 8 -o " + f + "/v.vdt", "map preset gray --bits 16 -o " + f + "/m16.vmt",
          "map preset gray --voxel-bits 8 -o " + f + "/m.vmt", "export " + f + "/v.vdt -o " + f + "/v.nrrd",
          "render " + f + "/v.vdt --map " + f + "/m16.vmt -o " + f + "/p.png",
          "map to-csv " + f + "/m.vmt -o " + f + "/m.csv"}) {
      const test::CliResult r = test::RunVrc(args, f);
      ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    }
    std::ofstream(f + "/r.raw", std::ios::binary) << std::string(64, '\x07');  // 4 x 4 x 4 u8
  }
  static void TearDownTestSuite() {
    delete fixtures_;
    fixtures_ = nullptr;
  }
  static std::string Expand(const std::string& base) {
    return std::regex_replace(base, std::regex("F/"), fixtures_->path() + "/");
  }
  static test::TempDir* fixtures_;
};
test::TempDir* ExitCodes::fixtures_ = nullptr;

// The leaf commands of kBase, one test each (they run in parallel under
// ctest); the list is checked against `vrc --help` below.
const char* const kCommands[] = {
    "generate sphere", "generate onion", "generate marschner-lobb", "generate blobs", "new",
    "import", "import raw", "info", "map preset", "map from-csv", "map to-csv", "map edit",
    "map show", "histogram", "sheet", "render", "orbit", "compare", "analyze", "bench",
    "serve", "export", "regress"};

TEST(ExitCodesWalk, EveryCommandOfHelpHasABaseLine) {
  test::TempDir tmp;
  std::vector<std::string> leaves;
  Leaves("", tmp.path(), &leaves);
  EXPECT_GE(leaves.size(), 20u);
  std::set<std::string> listed(std::begin(kCommands), std::end(kCommands));
  for (const std::string& c : leaves) {
    EXPECT_TRUE(kBase.count(c)) << "vrc " << c << ": add a command line to kBase";
    EXPECT_TRUE(listed.count(c)) << "vrc " << c << ": add it to kCommands";
  }
  EXPECT_EQ(leaves.size(), kBase.size());
}

TEST_P(ExitCodes, MalformedValuesAreBadUsage) {
  const std::string cmd = GetParam();
  test::TempDir tmp;
  const Help h = ParseHelp(HelpOf(cmd, tmp.path()));
  if (cmd != "info") {
    ASSERT_FALSE(h.options.empty()) << "vrc " << cmd << " --help: no option parsed";
  }
  // The base line runs.
  {
    const std::string out = tmp.File("base");
    fs::create_directories(out);
    const test::CliResult r = test::RunVrcWith(
        "cd '" + out + "' && timeout " + (cmd == "serve" ? "3 " : "120 "),
        cmd + " " + Expand(kBase.at(cmd)), tmp.path());
    EXPECT_EQ(r.code, cmd == "serve" ? 124 : 0) << "vrc " << cmd << " " << kBase.at(cmd) << ": "
                                                << r.err;
  }
  int probes = 0;
  for (const std::string& option : h.options) {
    const Accepts* row = RowOf(cmd, option);
    if (!row) {
      ADD_FAILURE() << "vrc " << cmd << " " << option
                    << ": no row in kAccepts (add the probe values it takes)";
      continue;
    }
    const std::vector<std::string> names = NamesOf(option);
    std::string base = kBase.at(cmd);
    for (const Override& o : kOverrides) {
      if (o.cmd == cmd && o.option == option) base = o.base;
    }
    // The base without the option itself.
    std::vector<std::string> words = Words(Expand(base)), kept;
    for (size_t i = 0; i < words.size(); ++i) {
      bool is = false;
      for (const std::string& n : names) is = is || words[i] == n;
      if (is) {
        ++i;
        continue;
      }
      kept.push_back(words[i]);
    }
    std::string args = cmd;
    for (const std::string& w : kept) args += " " + w;
    for (const std::string& value : kProbes) {
      const std::string out = tmp.File("p" + std::to_string(probes++));
      fs::create_directories(out);
      const std::string line = args + " " + names.back() + " '" + value + "'";
      const test::CliResult r = test::RunVrcWith(
          "cd '" + out + "' && timeout " + (cmd == "serve" ? "3 " : "120 "), line, tmp.path());
      ASSERT_GE(r.code, 0) << "vrc " << line << ": killed by a signal";
      if (row->values.count(value)) {  // taken: any outcome but a crash
        EXPECT_TRUE(r.code <= 2 || r.code == 124) << "vrc " << line << ": exit " << r.code;
        continue;
      }
      EXPECT_EQ(r.code, 2) << "vrc " << line << ": " << r.err;
      EXPECT_TRUE(r.OneLineError()) << "vrc " << line << ": not one line: " << r.err;
      bool named = false;
      for (const std::string& n : names) named = named || r.err.find(n) != std::string::npos;
      EXPECT_TRUE(named) << "vrc " << line << ": the message does not name " << option << ": "
                         << r.err;
      EXPECT_EQ(test::CountFiles(out), 0) << "vrc " << line << ": wrote a file";
    }
  }
  std::printf("vrc %s: %zu options, %d probes\n", cmd.c_str(), h.options.size(), probes);
}

INSTANTIATE_TEST_SUITE_P(AllCommands, ExitCodes, ::testing::ValuesIn(kCommands),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string n = p.param;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace vrc
