#pragma once
// How a DDS bridge talks to its peer: plain values, validated once (dds.* parameters).

#include <string>

namespace wbc::dds {

enum class Transport { SharedMemory, Udp };

struct DdsSettings {
  int domain = 0;                        // DDS domain id; the two processes of a pair share it
  Transport transport = Transport::Udp;
  bool reliable = true;                  // RELIABLE (default) or BEST_EFFORT
  int history = 1;                       // KEEP_LAST depth of every writer and reader
  std::string prefix = "wbc";            // topics are PREFIX/robot_state, PREFIX/joint_command, ...

  // Empty when valid, else what is wrong ("domain 300 is out of range [0, 232]").
  std::string check() const;
};

// "shm" / "udp"; false for anything else.
bool parse_transport(const std::string& text, Transport& out);
const char* to_string(Transport t);

}  // namespace wbc::dds
