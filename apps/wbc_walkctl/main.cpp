// wbc_walkctl: sends a walking command to a distributed run's controller over DDS
// (PREFIX/walk_command; dist_controller_command.xml walks by it).
//   wbc_walkctl [--vx M/S] [--vy M/S] [--yaw-rate RAD/S] [--stop | --end] [--domain N]
//               [--transport udp|shm] [--prefix P]
// --stop: close the feet and stand (a later command walks again); --end: stop, and the run ends
// once the robot stands.
// Waits until a controller reads the topic (10 s), sends the command reliably (the last one is kept
// for a controller that joins later), waits for its acknowledgement and exits 0; exit 2 on bad
// usage, 1 when no controller is there.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "dds_link.hpp"

namespace {

const char* kUsage =
    "usage: wbc_walkctl [--vx M/S] [--vy M/S] [--yaw-rate RAD/S] [--stop | --end] [--domain N] "
    "[--transport udp|shm] [--prefix P]";

int usage(const std::string& why) {
  std::fprintf(stderr, "wbc_walkctl: %s\n%s\n", why.c_str(), kUsage);
  return 2;
}

bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (!*text || *end || !std::isfinite(v)) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wbc;
  dds::DdsSettings s;
  double vx = 0, vy = 0, yaw_rate = 0;
  bool stop = false, end = false, moving = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--stop" || a == "--end") {
      (a == "--stop" ? stop : end) = true;
      continue;
    }
    if (a == "--help" || a == "-h") {
      std::printf("%s\n", kUsage);
      return 0;
    }
    if (i + 1 >= argc) return usage(a + " needs a value");
    const char* v = argv[++i];
    double x = 0;
    if (a == "--vx" || a == "--vy" || a == "--yaw-rate") {
      if (!parse_number(v, x)) return usage(a + " expects a number, got '" + v + "'");
      (a == "--vx" ? vx : a == "--vy" ? vy : yaw_rate) = x;
      moving = true;
    } else if (a == "--domain") {
      if (!parse_number(v, x) || x != std::floor(x)) return usage("--domain expects an integer");
      s.domain = static_cast<int>(x);
    } else if (a == "--transport") {
      if (!dds::parse_transport(v, s.transport)) return usage("--transport expects shm or udp");
    } else if (a == "--prefix") {
      s.prefix = v;
      if (s.prefix.empty()) return usage("--prefix must not be empty");
    } else {
      return usage("unknown option " + a);
    }
  }
  if (stop && end) return usage("--stop and --end exclude each other (--end stops too)");
  if ((stop || end) && moving) return usage(std::string(stop ? "--stop" : "--end") + " takes no --vx, --vy or --yaw-rate");
  if (std::string err = s.check(); !err.empty()) return usage("--domain: " + err);
  try {
    dds::DdsLink link(s, dds::Side::Tool);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (link.matched_walk_readers() < 1) {
      if (std::chrono::steady_clock::now() > until) {
        std::fprintf(stderr, "wbc_walkctl: no controller reads %s/walk_command on domain %d (%s) after 10 s\n",
                     s.prefix.c_str(), s.domain, dds::to_string(s.transport));
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    msg::WalkCommand c;
    c.walk(!stop && !end);
    c.end_run(end);
    c.vx(vx);
    c.vy(vy);
    c.yaw_rate(yaw_rate);
    link.write(c);
    link.flush(std::chrono::seconds(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbc_walkctl: %s\n", e.what());
    return 1;
  }
  return 0;
}
