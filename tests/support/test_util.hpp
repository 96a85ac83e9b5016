#pragma once
// Helpers shared by the framework tests: build a graph from XML text against the in-process test
// types, capture ConfigErrors, run the real wbc_host binary.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "graph/graph.hpp"
#include "test_components.hpp"

namespace wbc::test {

inline const TypeRegistry& registry() {
  static TypeRegistry r = [] {
    TypeRegistry t;
    register_test_types(t);
    return t;
  }();
  return r;
}

inline Graph build_text(const std::string& xml, const std::string& name = "g.xml",
                        const std::string& dir = ".") {
  Graph g = build_graph(load_graph_text(xml, name, dir), registry());
  configure_graph(g);
  return g;
}

// The message of the ConfigError that loading/building/configuring xml throws ("" if none).
inline std::string config_error(const std::string& xml, const std::string& name = "g.xml",
                                const std::string& dir = ".") {
  try {
    build_text(xml, name, dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The directories temp_dir() made in this test program. When every test of the program passed,
// they are removed at its end (a whole suite leaves ~1 GB of logs otherwise); after a failure
// they stay for a look, and WBC_KEEP_TEST_DIRS=1 keeps them always.
inline std::vector<std::filesystem::path>& temp_dirs_made() {
  static std::vector<std::filesystem::path> dirs;
  return dirs;
}
class RemoveTempDirsWhenAllPassed : public ::testing::EmptyTestEventListener {
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    if (!unit.Passed() || std::getenv("WBC_KEEP_TEST_DIRS")) return;
    std::error_code ec;
    for (const auto& d : temp_dirs_made()) std::filesystem::remove_all(d, ec);
  }
};
inline const bool kRemoveTempDirsWhenAllPassed = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new RemoveTempDirsWhenAllPassed);
  return true;
}();

// A fresh directory under the test's temp dir.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() /
           ("wbc_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  temp_dirs_made().push_back(p);
  return p;
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs a command through the shell, capturing stdout and stderr separately.
inline RunResult run_command(const std::string& cmd) {
  auto dir = temp_dir("cmd");
  std::string full = cmd + " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  int status = std::system(full.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(dir / "out");
  r.err = read_file(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

// A run of the real wbc_host from the source tree: DIR/s.json is the summary, DIR/log the
// --log directory when asked for.
struct GraphRun {
  RunResult r;
  std::string summary;
  std::filesystem::path dir, log;
};

inline GraphRun run_graph(const std::string& root, const std::string& host, const std::string& graph,
                          const std::string& name, const std::string& args, bool with_log) {
  GraphRun g;
  g.dir = temp_dir(name);
  g.log = g.dir / "log";
  g.r = run_command("cd " + root + " && " + host + " " + graph + " --quiet --summary " +
                    (g.dir / "s.json").string() + (with_log ? " --log " + g.log.string() : std::string()) +
                    " " + args);
  g.summary = read_file(g.dir / "s.json");
  return g;
}

// A number from a summary JSON text: "key": N, or element `index` of "key": [a, b, c].
inline double summary_number(const std::string& s, const std::string& key, int index = -1) {
  auto p = s.find("\"" + key + "\": ");
  if (p == std::string::npos) return NAN;
  p += key.size() + 4;
  if (index >= 0) {
    p = s.find('[', p) + 1;
    for (int i = 0; i < index; ++i) p = s.find(',', p) + 1;
  }
  return std::strtod(s.c_str() + p, nullptr);
}

}  // namespace wbc::test
