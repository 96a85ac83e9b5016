// wbc_simctl: pauses or resumes a distributed run (dist_sim.xml + dist_controller.xml) over DDS.
//   wbc_simctl pause|resume [--domain N] [--transport udp|shm] [--peers N]   (default udp)
// Waits until `peers` readers (default 2: simulator and controller) have matched, sends the
// SimControl, waits for its acknowledgement and exits 0; exit 2 on bad usage, 1 on no peers.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "dds_link.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr, "wbc_simctl: %s\nusage: wbc_simctl pause|resume [--domain N] [--transport udp|shm] [--peers N]\n", why);
  return 2;
}

bool parse_int(const char* text, int& out) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!*text || *end) return false;
  out = static_cast<int>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wbc;
  if (argc < 2) return usage("missing command");
  const std::string cmd = argv[1];
  if (cmd != "pause" && cmd != "resume") return usage(("unknown command '" + cmd + "'").c_str());
  dds::DdsSettings s;
  int peers = 2;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage((a + " needs a value").c_str());
    const char* v = argv[++i];
    if (a == "--domain") {
      if (!parse_int(v, s.domain)) return usage("--domain expects an integer");
    } else if (a == "--transport") {
      if (!dds::parse_transport(v, s.transport)) return usage("--transport expects shm or udp");
    } else if (a == "--peers") {
      if (!parse_int(v, peers) || peers < 1) return usage("--peers expects a positive integer");
    } else {
      return usage(("unknown option " + a).c_str());
    }
  }
  if (std::string err = s.check(); !err.empty()) return usage(("--domain: " + err).c_str());
  try {
    dds::DdsLink link(s, dds::Side::Tool);
    if (!link.wait_for_peers(peers, std::chrono::seconds(10))) {
      std::fprintf(stderr, "wbc_simctl: %d of %d peers on domain %d (%s) after 10 s\n", link.matched_peers(), peers,
                   s.domain, dds::to_string(s.transport));
      return 1;
    }
    msg::SimControl c;
    c.command(cmd == "pause" ? msg::SIM_PAUSE : msg::SIM_RESUME);
    link.write(c);
    link.flush(std::chrono::seconds(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbc_simctl: %s\n", e.what());
    return 1;
  }
  return 0;
}
