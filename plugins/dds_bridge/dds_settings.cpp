#include "dds_settings.hpp"

#include <sched.h>

namespace wbc::dds {

namespace {

std::string allowed_cpus() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return "?";
  std::string out;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) out += (out.empty() ? "" : ",") + std::to_string(c);
  return out;
}

bool cpu_allowed(int cpu) {
  cpu_set_t set;
  return cpu < CPU_SETSIZE && sched_getaffinity(0, sizeof set, &set) == 0 && CPU_ISSET(cpu, &set);
}

}  // namespace

std::string DdsSettings::check() const {
  // Fast DDS derives ports from the domain id; 232 is the largest that keeps them valid.
  if (domain < 0 || domain > 232) return "domain " + std::to_string(domain) + " is out of range [0, 232]";
  if (history < 1 || history > 1000) return "history " + std::to_string(history) + " is out of range [1, 1000]";
  if (prefix.empty() || prefix.find_first_of(" \t\n") != std::string::npos)
    return "topic prefix '" + prefix + "' must be a non-empty word";
  for (int c : {cpu, io_cpu})
    if (c < -1 || (c >= 0 && !cpu_allowed(c)))
      return "CPU " + std::to_string(c) + " is not one this process may run on (" + allowed_cpus() + ")";
  return {};
}

bool parse_transport(const std::string& text, Transport& out) {
  if (text == "shm") out = Transport::SharedMemory;
  else if (text == "udp") out = Transport::Udp;
  else return false;
  return true;
}

const char* to_string(Transport t) { return t == Transport::SharedMemory ? "shm" : "udp"; }

}  // namespace wbc::dds
