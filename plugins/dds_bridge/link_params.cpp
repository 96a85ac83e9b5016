#include "link_params.hpp"

#include "wbc/parameter.hpp"

namespace wbc::dds {

void LinkParams::declare(Interface& io) {
  io.param("domain", domain, 0).range(0, 232).doc("DDS domain id; both processes of a pair use the same");
  io.param("transport", transport, "udp").choices({"shm", "udp"})
      .doc("udp: UDPv4 (across machines, or loopback; survives killed peers); shm: shared memory (same "
           "machine; no faster than udp here, and a killed peer can stall the survivor in Fast DDS for seconds)");
  io.param("reliability", reliability, "best_effort").choices({"reliable", "best_effort"})
      .doc("QoS reliability of the state, command and status topics (the lockstep re-sends a lost "
           "sample itself; reliable costs ~50 us more per round trip); control and summary are reliable");
  io.param("history", history, 1).range(1, 1000).doc("QoS KEEP_LAST depth of every writer and reader");
  io.param("prefix", prefix, "wbc").doc("topic names are PREFIX/robot_state, PREFIX/joint_command, ...");
  io.param("timeout_ms", timeout_ms, 50.0).unit("ms").range(0.1, 60000)
      .doc("the peer counts as lost after this long without its answer");
  io.param("wait", wait_mode, "block").choices({"block", "spin"})
      .doc("waiting for the peer's answer in lockstep: block (sleep in Fast DDS) or spin (poll, "
           "yielding the CPU: a shorter round trip, a busy CPU; best with dds.cpu / dds.io_cpu)");
  io.param("cpu", cpu, -1).range(-1, 1023)
      .doc("pin this process's tick thread to this CPU (-1: no pinning)");
  io.param("io_cpu", io_cpu, -1).range(-1, 1023)
      .doc("pin Fast DDS's threads of this process to this CPU (-1: the same as dds.cpu)");
  io.param("wait_s", wait_s, 30.0).unit("s").range(0, 3600)
      .doc("how long to wait for the peer to appear (either process may start first)");
}

DdsSettings LinkParams::settings() const {
  DdsSettings s;
  s.domain = domain;
  if (!parse_transport(transport, s.transport)) throw ParamError("transport", "expects shm or udp");
  s.reliable = reliability == "reliable";
  s.history = history;
  s.prefix = prefix;
  s.wait = wait_mode == "spin" ? Wait::Spin : Wait::Block;
  // Checked one by one to name the parameter that is wrong (domain and history have their ranges).
  if (std::string err = s.check(); !err.empty()) throw ParamError("prefix", err);
  s.cpu = cpu;
  if (std::string err = s.check(); !err.empty()) throw ParamError("cpu", err);
  s.io_cpu = io_cpu;
  if (std::string err = s.check(); !err.empty()) throw ParamError("io_cpu", err);
  return s;
}

std::unique_ptr<DdsLink> LinkParams::open(Side side) const {
  const DdsSettings s = settings();
  try {
    return std::make_unique<DdsLink>(s, side);
  } catch (const std::exception& e) {
    throw ParamError("domain", e.what());
  }
}

}  // namespace wbc::dds
