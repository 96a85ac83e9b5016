// The DDS link's cost. (1) Lockstep round trip, state out and command back, through DdsLink with
// the converters, against a bare Fast DDS ping-pong of the same generated messages with the same
// QoS, transport by transport, in the same binary; the echo side is this binary again, started
// as a child process (`--echo`; fork alone would copy Fast DDS's threads' state).
// (2) The walk_impedance real-time factor in one wbc_host process against dist_sim.xml +
// dist_controller.xml, run in pairs back to back, for the link's settings: default (best-effort,
// blocking), reliable, and the fast recipe (spin, cross-pinned). Run e.g.
//   build/bin/bench_dds --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds_link.hpp"
#include "message_convert.hpp"
#include "wbc/msg/JointCommandPubSubTypes.h"
#include "wbc/msg/RobotStatePubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using namespace wbc;
namespace wd = wbc::dds;
using namespace std::chrono_literals;

namespace {

constexpr int kJoints = 22;
constexpr std::uint64_t kStop = ~0ull;
std::atomic<int> next_domain{150};

RobotState walking_state() {
  RobotState s;
  s.nj = kJoints;
  for (int j = 0; j < kJoints; ++j) s.q[j] = 0.01 * j;
  s.base_quat = {1, 0, 0, 0};
  return s;
}

// How one round-trip benchmark runs: transport, reliability, waiting, and whether the two
// processes are cross-pinned (this side's tick thread on CPU 0 and its Fast DDS threads on CPU 1,
// the echo side the other way round), as the README's fast lockstep recipe does.
struct Variant {
  wd::Transport transport = wd::Transport::Udp;
  bool reliable = false, spin = false, pinned = false;
  std::string text() const {
    return std::string(wd::to_string(transport)) + "," + (reliable ? "rel" : "be") + "," + (spin ? "spin" : "block") +
           "," + (pinned ? "pin" : "nopin");
  }
  static Variant parse(const std::string& t) {
    Variant v;
    wd::parse_transport(t.substr(0, 3), v.transport);
    v.reliable = t.find(",rel,") != std::string::npos;
    v.spin = t.find(",spin,") != std::string::npos;
    v.pinned = t.find(",pin") != std::string::npos;
    return v;
  }
  // The DdsLink settings of the bench side (echo = false) or of the echo side.
  wd::DdsSettings settings(int domain, bool echo) const {
    wd::DdsSettings s;
    s.domain = domain;
    s.transport = transport;
    s.reliable = reliable;
    s.wait = spin ? wd::Wait::Spin : wd::Wait::Block;
    if (pinned) {
      s.cpu = echo ? 1 : 0;
      s.io_cpu = echo ? 0 : 1;
    }
    return s;
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  sched_setaffinity(0, sizeof set, &set);
}

// ---- the bare ping-pong: plain Fast DDS, the same types, QoS, transports and pinning as DdsLink,
// waiting the plain way (wait_for_unread_message)

struct Bare {
  fdds::DomainParticipant* p = nullptr;
  fdds::DataWriter* w = nullptr;
  fdds::DataReader* r = nullptr;
  Bare(int domain, const Variant& v, bool writes_state) {
    if (v.pinned) pin(writes_state ? 1 : 0);  // Fast DDS's threads inherit this
    fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
    pq.transport().use_builtin_transports = false;
    if (v.transport == wd::Transport::SharedMemory)
      pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    else
      pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    p = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, pq);
    fdds::TypeSupport st(new msg::RobotStatePubSubType()), ct(new msg::JointCommandPubSubType());
    st.register_type(p);
    ct.register_type(p);
    auto* ts = p->create_topic("bare/state", st.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* tc = p->create_topic("bare/command", ct.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    wq.reliability().kind = rq.reliability().kind =
        v.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    wq.history().kind = rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = rq.history().depth = 1;
    wq.durability().kind = rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    wq.data_sharing().off();
    rq.data_sharing().off();
    wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
    w = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(writes_state ? ts : tc, wq);
    r = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(writes_state ? tc : ts, rq);
    if (v.pinned) pin(writes_state ? 0 : 1);
  }
  ~Bare() {
    p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
  bool take(void* m, std::chrono::nanoseconds timeout) {
    fdds::SampleInfo info;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      while (r->take_next_sample(m, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) return true;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left.count() <= 0 ||
          !r->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, static_cast<uint32_t>(std::min<long long>(left.count(), 999'999'999)))))
        return false;
    }
  }
  bool matched() {
    fdds::PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    return s.current_count > 0;
  }
};

// A best-effort sample can be lost (on loopback: rarely, e.g. while the peer's reader is still
// matching); the bench side then writes its state again after this long, as DdsSimLink does.
constexpr auto kResend = 5ms;

// The echo side, in a child process: answers every state with a command until kStop (a state
// seen again is answered again).
[[noreturn]] void echo_link(int domain, const Variant& v) {
  wd::DdsLink link(v.settings(domain, true), wd::Side::Controller);
  link.spinning(true);
  msg::RobotState m;
  msg::JointCommand c;
  RobotState in;
  JointCommand out;
  out.nj = kJoints;
  while (link.take(m, 10s)) {
    if (m.step() == kStop) break;
    if (wd::from_message(m, kJoints, in) != wd::SampleCheck::Ok) _exit(3);
    out.step = in.step;
    for (int j = 0; j < kJoints; ++j) out.tau[j] = -in.q[j];
    wd::to_message(out, c);
    link.write(c);
  }
  _exit(0);
}

[[noreturn]] void echo_bare(int domain, const Variant& v) {
  Bare b(domain, v, false);
  msg::RobotState m;
  msg::JointCommand c;
  c.tau(std::vector<double>(kJoints, 0.5));
  while (b.take(&m, 10s)) {
    if (m.step() == kStop) break;
    c.step(m.step());
    b.w->write(&c);
  }
  _exit(0);
}

void round_trip(benchmark::State& bs, bool bare, const Variant& v) {
  const int domain = next_domain++;
  const pid_t child = fork();
  if (child == 0) {
    const std::string d = std::to_string(domain), vt = v.text();
    execl("/proc/self/exe", "bench_dds", "--echo", bare ? "bare" : "link", d.c_str(), vt.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  cpu_set_t before;
  sched_getaffinity(0, sizeof before, &before);
  std::uint64_t step = 0;
  long long resent = 0, late = 0;
  std::vector<double> us;
  us.reserve(static_cast<size_t>(bs.max_iterations));
  auto t0 = std::chrono::steady_clock::now();
  auto lap = [&] {
    const auto t = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t - t0).count());
    t0 = t;
  };
  if (bare) {
    Bare b(domain, v, true);
    while (!b.matched()) std::this_thread::sleep_for(1ms);
    msg::RobotState m;
    wd::to_message(walking_state(), m);
    msg::JointCommand c;
    for (auto _ : bs) {
      m.step(step);
      b.w->write(&m);
      for (;;) {
        if (!b.take(&c, kResend)) {
          if (++resent > 1000) bs.SkipWithError("no answer");
          b.w->write(&m);
          continue;
        }
        if (c.step() == step) break;
        ++late;
      }
      ++step;
      lap();
    }
    m.step(kStop);
    b.w->write(&m);
    std::this_thread::sleep_for(50ms);
  } else {
    wd::DdsLink link(v.settings(domain, false), wd::Side::Simulator);
    if (!link.wait_for_peers(1, 10s)) bs.SkipWithError("no echo side");
    link.spinning(true);
    RobotState state = walking_state();
    JointCommand cmd;
    msg::RobotState m;
    msg::JointCommand c;
    for (auto _ : bs) {
      state.step = step;
      wd::to_message(state, m);
      link.write(m);
      for (;;) {
        if (!link.take(c, kResend)) {
          if (++resent > 1000) bs.SkipWithError("no answer");
          link.write(m);
          continue;
        }
        if (wd::from_message(c, kJoints, cmd) != wd::SampleCheck::Ok) bs.SkipWithError("bad answer");
        if (cmd.step == step) break;
        ++late;
      }
      ++step;
      lap();
    }
    m.step(kStop);
    link.write(m);
    std::this_thread::sleep_for(50ms);
  }
  sched_setaffinity(0, sizeof before, &before);
  // A resend answered twice shows as a late answer: the first was slow, not lost.
  bs.counters["resent"] = static_cast<double>(resent);
  bs.counters["late"] = static_cast<double>(late);
  us.erase(us.begin());  // the first lap includes the start
  bs.counters["median_us"] = median(us);
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
}

const Variant kShm{wd::Transport::SharedMemory}, kUdp{wd::Transport::Udp};
const Variant kUdpReliable{wd::Transport::Udp, true};
const Variant kShmFast{wd::Transport::SharedMemory, false, true, true}, kUdpFast{wd::Transport::Udp, false, true, true};

// The default link (best-effort, blocking, no pinning), reliable, and the fast recipe (spin +
// cross-pinned), each against the bare ping-pong with the same QoS and pinning.
void BM_RoundTripBareShm(benchmark::State& s) { round_trip(s, true, kShm); }
void BM_RoundTripLinkShm(benchmark::State& s) { round_trip(s, false, kShm); }
void BM_RoundTripBareUdp(benchmark::State& s) { round_trip(s, true, kUdp); }
void BM_RoundTripLinkUdp(benchmark::State& s) { round_trip(s, false, kUdp); }
void BM_RoundTripBareUdpReliable(benchmark::State& s) { round_trip(s, true, kUdpReliable); }
void BM_RoundTripLinkUdpReliable(benchmark::State& s) { round_trip(s, false, kUdpReliable); }
void BM_RoundTripBareShmPinned(benchmark::State& s) { round_trip(s, true, kShmFast); }
void BM_RoundTripLinkShmSpinPinned(benchmark::State& s) { round_trip(s, false, kShmFast); }
void BM_RoundTripBareUdpPinned(benchmark::State& s) { round_trip(s, true, kUdpFast); }
void BM_RoundTripLinkUdpSpinPinned(benchmark::State& s) { round_trip(s, false, kUdpFast); }
BENCHMARK(BM_RoundTripBareShm)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkShm)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripBareUdp)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkUdp)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripBareUdpReliable)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkUdpReliable)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripBareShmPinned)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkShmSpinPinned)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripBareUdpPinned)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkUdpSpinPinned)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// ---- whole runs: walk_impedance in one process and split over two

// A number of the summary (the first key of that name), 0 when absent.
double summary_number(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\": ");
  return p == std::string::npos ? 0 : std::strtod(json.c_str() + p + key.size() + 4, nullptr);
}

// The real-time factor of one walk, and over its lockstep only: without the simulator's wait
// for the controller to start and configure (dds.join_wait_s), which an in-process run does
// before its clock starts. In one process both are the same.
struct WalkRtf {
  double rtf = 0, lockstep_rtf = 0;
};

// One walk; `distributed` false: in one process, else split with these --set options.
WalkRtf walk_once(const std::string& sim_set, const std::string& ctrl_set, bool distributed) {
  const std::string root = WBC_BENCH_SOURCE_DIR, host = WBC_BENCH_HOST;
  const std::string out = "/tmp/wbc_bench_dds_" + std::to_string(getpid()) + ".json";
  std::string cmd;
  if (!distributed) {
    cmd = "cd " + root + " && " + host + " configs/graphs/walk_impedance.xml --quiet --summary " + out;
  } else {
    const std::string d = " --set dds.domain=" + std::to_string(next_domain++);
    cmd = "cd " + root + " && (" + host + " configs/graphs/dist_controller.xml --quiet" + d + ctrl_set + " & " + host +
          " configs/graphs/dist_sim.xml --quiet" + d + sim_set + " --summary " + out + "; wait)";
  }
  std::remove(out.c_str());
  if (std::system(cmd.c_str()) != 0) return {};
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string json = ss.str();
  const double sim = summary_number(json, "sim_time_s"), wall = summary_number(json, "wall_time_s");
  return {summary_number(json, "realtime_factor"), sim / (wall - summary_number(json, "join_wait_s"))};
}

// Each iteration: an in-process walk, then the distributed one; the counters are the medians of
// the real-time factors and of their ratios (pairs run back to back share the machine's mood).
void walk(benchmark::State& bs, const std::string& sim_set, const std::string& ctrl_set) {
  std::vector<double> in, dist, lockstep, ratio, lockstep_ratio;
  for (auto _ : bs) {
    const WalkRtf a = walk_once("", "", false), b = walk_once(sim_set, ctrl_set, true);
    if (a.rtf <= 0 || b.rtf <= 0) bs.SkipWithError("wbc_host failed");
    in.push_back(a.rtf);
    dist.push_back(b.rtf);
    lockstep.push_back(b.lockstep_rtf);
    ratio.push_back(b.rtf / a.rtf);
    lockstep_ratio.push_back(b.lockstep_rtf / a.rtf);
  }
  bs.counters["in_process_rtf"] = median(in);
  bs.counters["distributed_rtf"] = median(dist);
  bs.counters["lockstep_rtf"] = median(lockstep);
  bs.counters["ratio"] = median(ratio);
  bs.counters["lockstep_ratio"] = median(lockstep_ratio);
}
const std::string kFastSim = " --set dds.wait=spin --set dds.cpu=0 --set dds.io_cpu=1";
const std::string kFastCtrl = " --set dds.wait=spin --set dds.cpu=1 --set dds.io_cpu=0";
void BM_WalkDistributedUdp(benchmark::State& s) { walk(s, "", ""); }
void BM_WalkDistributedShm(benchmark::State& s) { walk(s, " --set dds.transport=shm", " --set dds.transport=shm"); }
void BM_WalkDistributedUdpReliable(benchmark::State& s) {
  walk(s, " --set dds.reliability=reliable", " --set dds.reliability=reliable");
}
void BM_WalkDistributedUdpSpinPinned(benchmark::State& s) { walk(s, kFastSim, kFastCtrl); }
void BM_WalkDistributedShmSpinPinned(benchmark::State& s) {
  walk(s, kFastSim + " --set dds.transport=shm", kFastCtrl + " --set dds.transport=shm");
}
BENCHMARK(BM_WalkDistributedUdp)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WalkDistributedShm)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WalkDistributedUdpReliable)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WalkDistributedUdpSpinPinned)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WalkDistributedShmSpinPinned)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--echo") {
    const Variant v = Variant::parse(argv[4]);
    if (std::string(argv[2]) == "bare") echo_bare(std::atoi(argv[3]), v);
    echo_link(std::atoi(argv[3]), v);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
