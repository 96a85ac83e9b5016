// What wbc_host writes, as a hostile user and a full disk see it (README "Reliability"): outputs
// checked before anything runs (exit 2), the summary and the logs complete or flagged, never cut
// next to exit 0; a log directory owned by one run at a time, an earlier run's logs removed.
#include "support/process.hpp"
#include "support/small_tmpfs.hpp"
#include "support/test_util.hpp"

#include <set>
#include <thread>

using namespace wbc::test;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kHost = WBC_TEST_HOST;
const std::string kConfigs = WBC_TEST_CONFIG_DIR;
const std::string kExample = kConfigs + "/graphs/example.xml";

RunResult example(const std::string& args) { return run_command(kHost + " " + kExample + " --quiet " + args); }

}  // namespace

TEST(HostOutputs, BadTargetsAreRefusedBeforeAnythingRuns) {
  auto dir = temp_dir("host_targets");
  const std::string graph_copy = (dir / "g.xml").string();
  fs::copy_file(kExample, graph_copy);
  const std::string before = read_file(graph_copy);
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {
           Case{"--summary " + graph_copy, "--summary " + graph_copy + ": is an input of this run (" + graph_copy + ")"},
           Case{"--summary /proc/self/wbc.json", "--summary /proc/self/wbc.json: not a place for output (/proc)"},
           Case{"--summary /dev/null", "--summary /dev/null: not a place for output (/dev)"},
           Case{"--summary " + (dir / "no" / "s.json").string(),
                "--summary " + (dir / "no" / "s.json").string() + ": no directory " + (dir / "no").string() + " to write into"},
           Case{"--summary " + dir.string(), "--summary " + dir.string() + ": is a directory"},
           Case{"--log " + graph_copy, "--log " + graph_copy + ": exists and is not a directory"},
           Case{"--log /sys/wbc_log", "--log /sys/wbc_log: not a place for output (/sys)"},
       }) {
    RunResult r = run_command(kHost + " " + graph_copy + " --quiet " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err, c.message + "\n") << c.args;
  }
  EXPECT_EQ(read_file(graph_copy), before);  // the graph is not overwritten
  EXPECT_FALSE(fs::exists(dir / "no"));
  // An unwritable directory (not for root, who may write anywhere).
  if (::geteuid() != 0) {
    fs::create_directories(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    RunResult r = example("--summary " + (dir / "ro" / "s.json").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("cannot write into"));
  }
  fs::remove_all(dir);
}

TEST(HostOutputs, SummaryOnAFullDiskIsExitOneAndNoFile) {
  SmallTmpfs fs_;
  if (!fs_.mount("summary", 64)) GTEST_SKIP() << "needs root to mount a tmpfs";
  fs_.fill(100);  // room for less than a summary
  const fs::path s = fs_.dir / "s.json";
  RunResult r = example("--summary " + s.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "wbc_host: --summary " + s.string() + ": No space left on device\n");
  EXPECT_FALSE(fs::exists(s));  // not a 0-byte or cut file
  for (const auto& e : fs::directory_iterator(fs_.dir)) EXPECT_EQ(e.path().filename(), "filler");
}

TEST(HostOutputs, LogsOnAFullDiskAreExitOneAndLeftPartial) {
  SmallTmpfs fs_;
  if (!fs_.mount("logs", 96)) GTEST_SKIP() << "needs root to mount a tmpfs";
  auto dir = temp_dir("host_full_logs");
  const fs::path log = fs_.dir / "log";
  RunResult r = example("--log " + log.string() + " --summary " + (dir / "s.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("wbc_host: --log: cannot write " + log.string() + "/"));
  EXPECT_THAT(r.err, HasSubstr(".csv.partial: No space left on device (logs left as .partial)"));
  for (const auto& e : fs::directory_iterator(log))
    EXPECT_NE(e.path().extension(), ".csv") << e.path() << ": a .csv is a complete log";
  const std::string s = read_file(dir / "s.json");
  EXPECT_THAT(s, HasSubstr("\"error\": \"--log: cannot write"));  // the summary says so too
  fs::remove_all(dir);
}

TEST(HostOutputs, ALogDirectoryHoldsOneRunAtATime) {
  auto dir = temp_dir("host_log_lock");
  const std::string log = (dir / "log").string();
  // A second run while the first (real time, 2 s) writes there.
  RunResult r = run_command("(" + kHost + " " + kExample + " --quiet --realtime --log " + log +
                            " >/dev/null 2>&1 &) ; sleep 0.7; " + kHost + " " + kExample + " --quiet --log " + log);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--log " + log + ": in use by another run (pid "));
  // Once it has ended (flock(1) waits for its lock), the directory is free again.
  ASSERT_EQ(run_command("flock -w 10 " + log + "/.wbc_host.lock true").exit_code, 0);
  EXPECT_EQ(example("--log " + log).exit_code, 0);
  fs::remove_all(dir);
}

TEST(HostOutputs, AGraphThatFailsToConfigureLeavesNoLogDirectoryAndKeepsAnEarlierRun) {
  // Nothing ran: a directory this run would have created is not left behind (holding only a lock
  // and a manifest of files never written), and an earlier run's logs there are kept.
  auto dir = temp_dir("host_log_configure_error");
  const fs::path log = dir / "log";
  const std::string bad = " --set sim.scene=" + (dir / "none.xml").string();
  const std::string graph = kConfigs + "/graphs/stand.xml --quiet --duration 0.01";
  RunResult r = run_command(kHost + " " + graph + bad + " --log " + log.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not found"));
  EXPECT_FALSE(fs::exists(log));
  ASSERT_EQ(run_command(kHost + " " + graph + " --log " + log.string()).exit_code, 0);
  std::set<std::string> before;
  for (const auto& e : fs::directory_iterator(log)) before.insert(e.path().filename().string());
  ASSERT_TRUE(before.count("sim.state.csv"));
  const std::string state = read_file(log / "sim.state.csv");
  r = run_command(kHost + " " + graph + bad + " --log " + log.string());
  EXPECT_EQ(r.exit_code, 2);
  std::set<std::string> after;
  for (const auto& e : fs::directory_iterator(log)) after.insert(e.path().filename().string());
  EXPECT_EQ(after, before);
  EXPECT_EQ(read_file(log / "sim.state.csv"), state);
  fs::remove_all(dir);
}

TEST(HostOutputs, AnEarlierRunsLogsAreRemovedOthersKept) {
  auto dir = temp_dir("host_log_stale");
  const fs::path log = dir / "log";
  ASSERT_EQ(example("--log " + log.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(log / "filter.out.csv"));
  write_file(log / "notes.txt", "mine");
  write_file(log / "other.csv", "a user's own csv");
  // The same directory for a graph that logs other ports: only its files and the user's remain.
  const fs::path g = dir / "source_only.xml";
  write_file(g, "<graph rate=\"1000\" duration=\"0.01\"><component name=\"src\" type=\"SignalSource\"/></graph>");
  RunResult r = run_command(kHost + " " + g.string() + " --quiet --log " + log.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(log)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{".wbc_host.lock", "wbc_log_files.txt", "src.out.csv", "summary.json",
                                          "notes.txt", "other.csv"}));
  // The log directory carries the run's summary, the same as --summary writes.
  const fs::path s = dir / "s.json";
  ASSERT_EQ(run_command(kHost + " " + g.string() + " --quiet --log " + log.string() + " --summary " + s.string()).exit_code, 0);
  const std::string a = read_file(s), b = read_file(log / "summary.json");
  EXPECT_THAT(b, HasSubstr("\"graph\": "));
  EXPECT_EQ(a, b);
  fs::remove_all(dir);
}

TEST(HostOutputs, ASummaryIsValidJsonWhateverBytesAPathHolds) {
  // A Latin-1 byte (0xE9) in the graph's path: the summary quotes it as U+00E9, valid UTF-8 JSON.
  auto dir = temp_dir("host_latin1");
  const fs::path graph = dir / std::string("caf\xe9.xml");
  fs::copy_file(kExample, graph);
  RunResult r = run_command(kHost + " '" + graph.string() + "' --quiet --duration 0.01 --summary " + (dir / "s.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = read_file(dir / "s.json");
  EXPECT_THAT(s, HasSubstr("caf\\u00e9.xml\""));
  EXPECT_EQ(s.find('\xe9'), std::string::npos);
  // What is valid UTF-8 stays as it is.
  const fs::path utf8 = dir / "caf\xc3\xa9.xml";
  fs::copy_file(kExample, utf8);
  r = run_command(kHost + " '" + utf8.string() + "' --quiet --duration 0.01 --summary " + (dir / "s2.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(read_file(dir / "s2.json"), HasSubstr("caf\xc3\xa9.xml\""));
  fs::remove_all(dir);
}

TEST(HostOutputs, ALowRateRealTimeRunStopsAtOnceOnSigint) {
  // 2 Hz in real time: the loop sleeps 0.5 s between ticks; SIGINT ends it within 20 ms of the
  // signal, not at the next tick, with the summary written.
  auto dir = temp_dir("host_sigint_lowrate");
  const fs::path g = dir / "slow.xml";
  write_file(g, "<graph rate=\"2\" duration=\"60\"><component name=\"src\" type=\"SignalSource\"/></graph>");
  Process host(kHost + " " + g.string() + " --quiet --realtime --summary " + (dir / "s.json").string(), dir / "out.txt",
               dir.string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1250));  // between two ticks
  const auto sent = std::chrono::steady_clock::now();
  host.kill(SIGINT);
  EXPECT_EQ(host.wait(std::chrono::seconds(5)), 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  std::printf("stopped %.3f s after SIGINT\n", took);
  EXPECT_LT(took, 0.25);  // the next tick was 0.25 s away
  EXPECT_THAT(read_file(dir / "s.json"), HasSubstr("\"stop_reason\": \"interrupted\""));
  fs::remove_all(dir);
}
