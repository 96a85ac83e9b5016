#pragma once
// How a DDS bridge talks to its peer: plain values, validated once (dds.* parameters).

#include <string>

namespace wbc::dds {

enum class Transport { SharedMemory, Udp };

// How a take() waits for a sample while the lockstep is running: Block sleeps in Fast DDS until
// the sample arrives; Spin polls (yielding the CPU) — no wake-up on the critical path, at the
// cost of a busy CPU while waiting.
enum class Wait { Block, Spin };

struct DdsSettings {
  int domain = 0;                        // DDS domain id; the two processes of a pair share it
  Transport transport = Transport::Udp;
  // QoS reliability of the lockstep streams (state, command, status): BEST_EFFORT by default, the
  // lockstep repairs a lost sample itself (the simulator re-sends its state). Control and the
  // controller's summary are always RELIABLE.
  bool reliable = false;
  int history = 1;                       // KEEP_LAST depth of every writer and reader
  std::string prefix = "wbc";            // topics are PREFIX/robot_state, PREFIX/joint_command, ...
  Wait wait = Wait::Block;
  // CPU of the thread that creates the link (the host's tick thread) and of Fast DDS's own threads
  // (receive, events); -1: leave the affinity as it is. io_cpu -1 with cpu set: both on cpu.
  int cpu = -1, io_cpu = -1;

  // Empty when valid, else what is wrong ("domain 300 is out of range [0, 232]").
  std::string check() const;
};

// "shm" / "udp"; false for anything else.
bool parse_transport(const std::string& text, Transport& out);
const char* to_string(Transport t);

}  // namespace wbc::dds
