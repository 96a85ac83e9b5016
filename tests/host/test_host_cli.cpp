// The real wbc_host binary as a user runs it: exit codes, one-line errors, --set on included
// graphs, --log, --summary, --list, --describe, determinism.
#include <cmath>
#include <sstream>

#include "support/test_util.hpp"

using namespace wbc::test;
using ::testing::HasSubstr;

namespace {

const std::string kHost = WBC_TEST_HOST;
const std::string kTestPlugins = WBC_TEST_FIXTURE_PLUGIN_DIR;
const std::string kFixtures = WBC_TEST_FIXTURE_DIR;
const std::string kConfigs = WBC_TEST_CONFIG_DIR;

std::string host(const std::string& args) {
  return kHost + " --plugin-path " + kTestPlugins + " " + args;
}
std::string fixture(const std::string& name) { return kFixtures + "/graphs/" + name; }

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string last_line(const std::string& s) {
  auto end = s.find_last_not_of('\n');
  auto start = s.rfind('\n', end);
  return s.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

TEST(HostCli, Help) {
  RunResult r = run_command(kHost + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("usage: wbc_host GRAPH.xml [--set NAME.PARAM=VALUE]..."));
}

TEST(HostCli, VersionIsTheBuildsCommitAndInEverySummary) {
  // --version names the commit the build was made from (and a hash of uncommitted changes to
  // tracked files, if any); every summary carries the same string, for sweeps to check builds by.
  RunResult r = run_command(kHost + " --version");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string source = std::filesystem::path(kConfigs).parent_path().string();
  const std::string head = run_command("git -C " + source + " rev-parse --short=12 HEAD 2>/dev/null").out;
  if (head.size() == 13) {
    EXPECT_THAT(r.out, ::testing::MatchesRegex("wbc_host [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-f]{12}(, dirty [0-9a-f]{12})?\\)\n"));
    EXPECT_THAT(r.out, HasSubstr("(git " + head.substr(0, 12)));
  } else {  // built from a tarball
    EXPECT_THAT(r.out, ::testing::MatchesRegex("wbc_host [0-9]+\\.[0-9]+\\.[0-9]+ \\(no git\\)\n"));
  }
  const std::string version = r.out.substr(9, r.out.size() - 10);
  // A relative graph path not under the working directory is found like data files (here: the
  // source tree), as an installed wbc_host finds share/wbc/configs.
  auto dir = temp_dir("host_version");
  r = run_command("cd " + dir.string() + " && " + kHost + " configs/graphs/example.xml --quiet --duration 0.01 --summary s.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(read_file(dir / "s.json"), HasSubstr("{\n  \"version\": \"" + version + "\",\n"));
  r = run_command(kHost + " --version=2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--version: takes no value\n");
  std::filesystem::remove_all(dir);
}

TEST(HostCli, ListAndDescribe) {
  RunResult r = run_command(kHost + " --list");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("GainFilter"));
  EXPECT_THAT(r.out, HasSubstr("SignalSource"));
  r = run_command(kHost + " --describe SignalSource");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("outputs:\n  out                  Signal"));
  EXPECT_THAT(r.out, HasSubstr("frequency            double  default=1 Hz range [0, 10000]"));
  EXPECT_THAT(r.out, HasSubstr("waveform             string  default=sine one of {sine, square, step, chirp}"));
  r = run_command(kHost + " --describe NoSuchType");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--describe: unknown component type 'NoSuchType'"));
}

TEST(HostCli, RunExampleWithLogAndSummary) {
  auto dir = temp_dir("host_example");
  RunResult r = run_command(kHost + " " + kConfigs + "/graphs/example.xml --quiet --log " +
                            (dir / "log").string() + " --summary " + (dir / "s.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet
  std::string s = read_file(dir / "s.json");
  EXPECT_THAT(s, HasSubstr("\"sim_time_s\": 2,"));
  EXPECT_THAT(s, HasSubstr("\"ticks\": 2000,"));
  EXPECT_THAT(s, HasSubstr("\"wall_time_s\": "));
  EXPECT_THAT(s, HasSubstr("\"realtime_factor\": "));
  EXPECT_THAT(s, HasSubstr("\"graph\": \"" + kConfigs + "/graphs/example.xml\""));
  for (const char* f : {"source.out.csv", "filter.out.csv", "loop.out.csv"}) {
    std::string csv = read_file(dir / "log" / f);
    EXPECT_EQ(count_lines(csv), 2001) << f;
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "time,v0,v1") << f;
  }
  // The last source sample is the 2 Hz sine at t = 1.999 s, channel 0.
  std::string src = read_file(dir / "log" / "source.out.csv");
  double t = 0, v0 = 0, v1 = 0;
  ASSERT_EQ(std::sscanf(last_line(src).c_str(), "%lf,%lf,%lf", &t, &v0, &v1), 3);
  EXPECT_DOUBLE_EQ(t, 1.999);
  EXPECT_NEAR(v0, std::sin(2 * M_PI * 2.0 * 1.999), 1e-12);
  EXPECT_NEAR(v1, std::sin(2 * M_PI * 2.0 * 1.999 + M_PI / 2), 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(HostCli, SetOverridesIncludedGraph) {
  auto dir = temp_dir("host_set");
  // counter_top.xml includes counter_base.xml (c.scale=2) and overrides a.offset=10.
  RunResult r = run_command(host(fixture("counter_top.xml") + " --quiet --set c.scale=3 --log " +
                                 (dir / "log").string() + " --duration 0.1"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double t, v0, v1;
  ASSERT_EQ(std::sscanf(last_line(read_file(dir / "log" / "c.out.csv")).c_str(), "%lf,%lf,%lf", &t,
                        &v0, &v1), 3);
  EXPECT_EQ(v0, 3.0 * 100);  // 100 ticks, scale from --set
  ASSERT_EQ(std::sscanf(last_line(read_file(dir / "log" / "a.out.csv")).c_str(), "%lf,%lf,%lf", &t,
                        &v0, &v1), 3);
  EXPECT_EQ(v0, 300.0 + 10);  // offset from the includer's <set>
  // Only the ports named by <log> are written.
  EXPECT_FALSE(std::filesystem::exists(dir / "log" / "a.count.csv"));
  std::filesystem::remove_all(dir);
}

TEST(HostCli, UnknownSetNameIsAnError) {
  auto dir = temp_dir("host_badset");
  RunResult r = run_command(host(fixture("counter_top.xml") + " --set c.scal=3 --log " +
                                 (dir / "log").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set c.scal=3: component 'c' (TestCounter) has no parameter 'scal' "
                   "(parameters: scale)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "log"));  // nothing ran
  r = run_command(host(fixture("counter_top.xml") + " --set zz.scale=3"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set zz.scale=3: unknown component 'zz' (graph has: c, a, k)\n");
  r = run_command(host(fixture("counter_top.xml") + " --set c.scale=abc"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set c.scale=abc: parameter 'c.scale' expects a number, got 'abc'\n");
  r = run_command(host(fixture("counter_top.xml") + " --set noequals"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set noequals: expects NAME.PARAM=VALUE\n");
  std::filesystem::remove_all(dir);
}

TEST(HostCli, BadOptions) {
  RunResult r = run_command(host(fixture("counter_top.xml") + " --duration abc"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--duration: expects a positive number of seconds, got 'abc'\n");
  r = run_command(host(fixture("counter_top.xml") + " --duration 0.0004"));  // would run forever
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::StartsWith("--duration 4e-04: shorter than one tick at "));
  for (const char* opt : {"--log", "--summary", "--plugin-path", "--describe"}) {
    r = run_command(host(fixture("counter_top.xml") + " " + opt + " ''"));
    EXPECT_EQ(r.exit_code, 2) << opt;
    EXPECT_EQ(r.err, std::string(opt) + ": needs a non-empty value, got ''\n");
    r = run_command(host(fixture("counter_top.xml") + " " + opt + "="));
    EXPECT_EQ(r.exit_code, 2) << opt;
  }
  r = run_command(host(fixture("counter_top.xml") + " --frobnicate"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--frobnicate: unknown option (see --help)\n");
  r = run_command(kHost);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "GRAPH.xml: missing graph file (see --help)\n");
  r = run_command(kHost + " /nonexistent.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "graph file '/nonexistent.xml' not found\n");
  r = run_command(host(fixture("counter_top.xml") + " --log"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--log: needs a value\n");
  r = run_command(host(fixture("counter_top.xml") + " --threads 4"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--threads: expects 1 or 2, got '4'\n");
}

TEST(HostCli, GraphErrorIsOneLineWithFileAndLine) {
  RunResult r = run_command(host(fixture("bad_connection.xml")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, fixture("bad_connection.xml") +
                       ":4: port type mismatch: 'c.out' is Signal, 'k.in' is test::Count\n");
  r = run_command(host(fixture("missing_plugin.xml")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1);
  EXPECT_THAT(r.err, HasSubstr(fixture("missing_plugin.xml") + ":2: plugin file '"));
  EXPECT_THAT(r.err, HasSubstr("no_such_plugin_dir/wbc_plugin_nope.so' not found (plugin paths searched: "));
}

TEST(HostCli, UnknownTypeListsPluginPaths) {
  auto dir = temp_dir("host_unknown_type");
  write_file(dir / "g.xml", "<graph>\n  <component name=\"x\" type=\"Nope\"/>\n</graph>\n");
  RunResult r = run_command(kHost + " " + (dir / "g.xml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1);
  EXPECT_THAT(r.err, HasSubstr((dir / "g.xml").string() + ":2: unknown component type 'Nope' (known: "
                               "CommandTimeline, ContactEstimator, DcmStabilizer, DdsControllerLink, DdsSimLink, GainFilter, "));
  EXPECT_THAT(r.err, HasSubstr(", SignalSource, "));
  EXPECT_THAT(r.err, HasSubstr("; plugin paths searched: " + std::string(WBC_TEST_BUILD_LIB_DIR) + ")"));
  std::filesystem::remove_all(dir);
}

TEST(HostCli, ComponentFailuresExitOneNamingTheInstance) {
  RunResult r = run_command(host(fixture("throw_configure.xml")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "wbc_host: component 'bad_apple' (TestThrower) failed in configure: deliberate "
                   "configure failure\n");
  auto dir = temp_dir("host_throw");
  r = run_command(host(fixture("throw_update.xml") + " --quiet --summary " + (dir / "s.json").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "wbc_host: component 'bad_apple' (TestThrower) failed in update at t=0.25 s: "
                   "deliberate update failure\n");
  std::string s = read_file(dir / "s.json");
  EXPECT_THAT(s, HasSubstr("\"ticks\": 250,"));
  EXPECT_THAT(s, HasSubstr("\"error\": \"component 'bad_apple'"));
  std::filesystem::remove_all(dir);
}

TEST(HostCli, ComponentCanEndTheRun) {
  auto dir = temp_dir("host_stop");
  RunResult r = run_command(host(fixture("stop_at_count.xml") + " --quiet --summary " +
                                 (dir / "s.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string s = read_file(dir / "s.json");
  EXPECT_THAT(s, HasSubstr("\"ticks\": 123,"));
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"count reached\""));
  EXPECT_THAT(s, HasSubstr("\"count_sink_last\": 123"));
  std::filesystem::remove_all(dir);
}

TEST(HostCli, TwoRunsGiveIdenticalLogs) {
  auto dir = temp_dir("host_det");
  for (const char* run : {"a", "b"}) {
    RunResult r = run_command(kHost + " " + kConfigs + "/graphs/example.xml --quiet --log " +
                              (dir / run).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* f : {"source.out.csv", "filter.out.csv", "loop.out.csv"}) {
    std::string a = read_file(dir / "a" / f);
    EXPECT_GT(a.size(), 10000u);
    EXPECT_EQ(a, read_file(dir / "b" / f)) << f;
  }
  std::filesystem::remove_all(dir);
}

TEST(HostCli, LogTickTimesWritesEachComponentsTimePerTick) {
  // --log-tick-times adds DIR/executor.tick_times.csv: a row per tick, a column per instance in
  // execution order (µs; nan where a component's divider skips the tick), and leaves every other
  // log file as it is; without --log it is refused before anything runs.
  auto dir = temp_dir("host_tick_times");
  const std::string graph = kConfigs + "/graphs/example.xml";
  for (const char* run : {"plain", "timed"}) {
    RunResult r = run_command(kHost + " " + graph + " --quiet --log " + (dir / run).string() +
                              (std::string(run) == "timed" ? " --log-tick-times" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "plain" / "executor.tick_times.csv"));
  for (const char* f : {"source.out.csv", "filter.out.csv", "loop.out.csv"})
    EXPECT_EQ(read_file(dir / "plain" / f), read_file(dir / "timed" / f)) << f;
  const std::string csv = read_file(dir / "timed" / "executor.tick_times.csv");
  EXPECT_EQ(count_lines(csv), 2001);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header, "time,source_us,filter_us,loop_us");
  int timed = 0, skipped = 0;
  std::istringstream rows(csv.substr(csv.find('\n') + 1));
  for (std::string row; std::getline(rows, row);) {
    double t = 0, a = -1, b = -1, c = -1;
    ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf", &t, &a, &b, &c), 4) << row;
    ASSERT_GT(a, 0.0) << row;  // the 1 kHz components, every tick
    ASSERT_GT(c, 0.0) << row;
    if (std::isnan(b)) ++skipped;  // the filter runs at 500 Hz: every other tick
    else if (b > 0.0) ++timed;
  }
  EXPECT_EQ(timed, 1000);
  EXPECT_EQ(skipped, 1000);
  RunResult r = run_command(kHost + " " + graph + " --log-tick-times");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--log-tick-times: needs --log DIR (it writes a file there)\n");
  std::filesystem::remove_all(dir);
}

TEST(HostCli, ProgressOnStderrUnlessQuiet) {
  // A run that takes longer than 2 s of wall time prints progress; --realtime makes it so.
  RunResult r = run_command(host(fixture("counter_base.xml") + " --realtime --duration 2.6"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("[wbc_host] sim "));
  EXPECT_THAT(r.err, HasSubstr("real-time factor 1.0"));
}

}  // namespace
