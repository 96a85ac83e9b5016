#pragma once
// The dds.* parameters both ends of a link declare (CONTRACTS: dds.domain, dds.transport,
// dds.timeout_ms), turned into DdsSettings once in configure.

#include <chrono>
#include <memory>
#include <string>

#include "dds_link.hpp"
#include "dds_settings.hpp"
#include "wbc/interface.hpp"

namespace wbc::dds {

struct LinkParams {
  int domain = 0;
  std::string transport = "udp", reliability = "best_effort", prefix = "wbc", wait_mode = "block";
  int history = 1;
  int cpu = -1, io_cpu = -1;
  double timeout_ms = 50;  // peer lost after this long without its answer (once joined)
  double wait_s = 30;      // how long to wait for the peer to first appear

  void declare(Interface& io);
  // Throws ParamError naming the parameter.
  DdsSettings settings() const;
  // This side's link on these settings; a Fast DDS failure becomes a ParamError on dds.domain.
  std::unique_ptr<DdsLink> open(Side side) const;
  std::chrono::nanoseconds timeout() const { return std::chrono::nanoseconds(static_cast<long long>(timeout_ms * 1e6)); }
  std::chrono::nanoseconds wait() const { return std::chrono::nanoseconds(static_cast<long long>(wait_s * 1e9)); }
};

}  // namespace wbc::dds
