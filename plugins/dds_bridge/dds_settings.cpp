#include "dds_settings.hpp"

namespace wbc::dds {

std::string DdsSettings::check() const {
  // Fast DDS derives ports from the domain id; 232 is the largest that keeps them valid.
  if (domain < 0 || domain > 232) return "domain " + std::to_string(domain) + " is out of range [0, 232]";
  if (history < 1 || history > 1000) return "history " + std::to_string(history) + " is out of range [1, 1000]";
  if (prefix.empty() || prefix.find_first_of(" \t\n") != std::string::npos)
    return "topic prefix '" + prefix + "' must be a non-empty word";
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
