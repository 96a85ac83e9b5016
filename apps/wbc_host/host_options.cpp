#include "host_options.hpp"

#include <charconv>
#include <cmath>

#include "wbc/error.hpp"

namespace wbc {

const char* host_usage() {
  return "usage: wbc_host GRAPH.xml [--set NAME.PARAM=VALUE]... [--duration SECONDS]\n"
         "                [--summary FILE.json] [--log DIR [--log-tick-times]] [--realtime] [--quiet]\n"
         "                [--viewer] [--threads 1|2] [--plugin-path DIR_OR_FILE]...\n"
         "       wbc_host --list [--plugin-path ...]      component types of all plugins\n"
         "       wbc_host --describe TYPE                 a type's ports and parameters\n"
         "       wbc_host --version                       the build: version and git hash\n"
         "       wbc_host --help\n"
         "\n"
         "  --set NAME.PARAM=VALUE  override a component parameter (also of included graphs)\n"
         "  --duration SECONDS      simulated time to run (default: the graph's own)\n"
         "  --summary FILE.json     write the run summary as one JSON object\n"
         "  --log DIR               write DIR/<instance>.<port>.csv, a row per tick\n"
         "  --log-tick-times        also DIR/executor.tick_times.csv: each component's update time\n"
         "                          per tick, in microseconds (a run's timing: not deterministic)\n"
         "  --realtime              pace the loop to the wall clock (default: as fast as possible)\n"
         "  --threads 1|2           2: the simulator prepares its next step on a second thread\n"
         "                          while the controller computes (same results; default 1)\n"
         "  --quiet                 no progress on stderr\n"
         "  --viewer                a live window on the simulator (space: pause, .: one tick,\n"
         "                          s: x0.25, r: real time, f: fast, Esc: close and end the run)\n"
         "  --plugin-path PATH      also load plugins from PATH (default: <exe>/../lib)\n"
         "exit status: 0 run completed (a fall is a result), 1 failure while running,\n"
         "             2 invalid graph, parameter or command line\n";
}

HostOptions parse_host_options(int argc, char** argv) {
  HostOptions o;
  auto fail = [](const std::string& opt, const std::string& msg) -> void {
    throw ConfigError(SourceLoc{"", 0, opt}, msg);
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    std::string value;
    bool has_inline = false;
    if (a.rfind("--", 0) == 0) {
      if (auto eq = a.find('='); eq != std::string::npos && a.rfind("--set", 0) != 0) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
        has_inline = true;
      } else if (a.rfind("--set=", 0) == 0) {
        value = a.substr(6);
        a = "--set";
        has_inline = true;
      }
    }
    auto take = [&]() -> std::string {
      if (has_inline) return value;
      if (i + 1 >= argc) fail(a, "needs a value");
      return argv[++i];
    };
    // A path or name: an empty one (--log "") would otherwise be taken for "not given".
    auto take_name = [&]() -> std::string {
      std::string v = take();
      if (v.empty()) fail(a, "needs a non-empty value, got ''");
      return v;
    };
    if (a == "--help" || a == "-h") o.mode = HostOptions::Mode::Help;
    else if (a == "--version") o.mode = HostOptions::Mode::Version;
    else if (a == "--list") o.mode = HostOptions::Mode::List;
    else if (a == "--describe") {
      o.mode = HostOptions::Mode::Describe;
      o.describe_type = take_name();
    } else if (a == "--set") {
      std::string s = take();
      size_t eq = s.find('='), dot = s.find('.');
      if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq)
        fail("--set " + s, "expects NAME.PARAM=VALUE");
      o.sets.push_back(s);
    } else if (a == "--duration") {
      std::string s = take();
      double d = 0;
      auto r = std::from_chars(s.data(), s.data() + s.size(), d);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(d) || d <= 0)
        fail("--duration", "expects a positive number of seconds, got '" + s + "'");
      o.duration_s = d;
    } else if (a == "--threads") {
      std::string s = take();
      if (s != "1" && s != "2") fail("--threads", "expects 1 or 2, got '" + s + "'");
      o.threads = s[0] - '0';
    } else if (a == "--summary") o.summary_file = take_name();
    else if (a == "--log") o.log_dir = take_name();
    else if (a == "--plugin-path") o.plugin_paths.push_back(take_name());
    else if (a == "--realtime") o.realtime = true;
    else if (a == "--log-tick-times") o.log_tick_times = true;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--viewer") o.viewer = true;
    else if (a.rfind("-", 0) == 0) fail(a, "unknown option (see --help)");
    else if (o.graph.empty()) o.graph = a;
    else fail(a, "unexpected argument: only one graph file is allowed");
    if (has_inline && (a == "--realtime" || a == "--quiet" || a == "--viewer" || a == "--list" || a == "--help" ||
                        a == "--version" || a == "--log-tick-times"))
      fail(a, "takes no value");
  }
  if (o.mode == HostOptions::Mode::Run && o.graph.empty())
    fail("GRAPH.xml", "missing graph file (see --help)");
  if (o.log_tick_times && o.log_dir.empty()) fail("--log-tick-times", "needs --log DIR (it writes a file there)");
  return o;
}

}  // namespace wbc
