#pragma once
// wbc_host's command line, parsed and validated once (see `wbc_host --help`).

#include <optional>
#include <string>
#include <vector>

namespace wbc {

struct HostOptions {
  enum class Mode { Run, List, Describe, Help, Version } mode = Mode::Run;
  std::string graph;
  std::string describe_type;
  std::vector<std::string> sets;  // "inst.param=value"
  std::vector<std::string> plugin_paths;
  std::optional<double> duration_s;
  std::string summary_file;
  std::string log_dir;
  bool realtime = false;
  bool log_tick_times = false;  // --log also gets the executor's per-tick component times
  bool quiet = false;
  bool viewer = false;  // add a Viewer on the simulator's state
  int threads = 1;      // 2: the simulator's prepare_next_update() on a second thread
};

// Throws ConfigError naming the option.
HostOptions parse_host_options(int argc, char** argv);
const char* host_usage();

}  // namespace wbc
