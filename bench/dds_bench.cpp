// The DDS link's cost. (1) Lockstep round trip, state out and command back, through DdsLink with
// the converters, against a bare Fast DDS ping-pong of the same generated messages with the same
// QoS, transport by transport, in the same binary; the echo side is this binary again, started
// as a child process (`--echo`; fork alone would copy Fast DDS's threads' state).
// (2) The walk_impedance real-time factor in one wbc_host process against dist_sim.xml +
// dist_controller.xml. Run e.g.
//   build/bin/bench_dds --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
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

// ---- the bare ping-pong: plain Fast DDS, the same types, QoS and transports as DdsLink

struct Bare {
  fdds::DomainParticipant* p = nullptr;
  fdds::DataWriter* w = nullptr;
  fdds::DataReader* r = nullptr;
  Bare(int domain, wd::Transport t, bool writes_state) {
    fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
    pq.transport().use_builtin_transports = false;
    if (t == wd::Transport::SharedMemory)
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
    wq.reliability().kind = rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.history().kind = rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = rq.history().depth = 1;
    wq.durability().kind = rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    wq.data_sharing().off();
    rq.data_sharing().off();
    wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
    w = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(writes_state ? ts : tc, wq);
    r = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(writes_state ? tc : ts, rq);
  }
  ~Bare() {
    p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
  bool take(void* m) {
    fdds::SampleInfo info;
    for (;;) {
      while (r->take_next_sample(m, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) return true;
      if (!r->wait_for_unread_message(eprosima::fastrtps::Duration_t(2, 0))) return false;
    }
  }
  bool matched() {
    fdds::PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    return s.current_count > 0;
  }
};

// The echo side, in a child process: answers every state with a command until kStop.
[[noreturn]] void echo_link(int domain, wd::Transport t) {
  wd::DdsSettings s;
  s.domain = domain;
  s.transport = t;
  wd::DdsLink link(s, wd::Side::Controller);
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

[[noreturn]] void echo_bare(int domain, wd::Transport t) {
  Bare b(domain, t, false);
  msg::RobotState m;
  msg::JointCommand c;
  c.tau(std::vector<double>(kJoints, 0.5));
  while (b.take(&m)) {
    if (m.step() == kStop) break;
    c.step(m.step());
    b.w->write(&c);
  }
  _exit(0);
}

void round_trip(benchmark::State& bs, bool bare, wd::Transport t) {
  const int domain = next_domain++;
  const pid_t child = fork();
  if (child == 0) {
    const std::string d = std::to_string(domain);
    execl("/proc/self/exe", "bench_dds", "--echo", bare ? "bare" : "link", d.c_str(),
          t == wd::Transport::SharedMemory ? "shm" : "udp", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::uint64_t step = 0;
  if (bare) {
    Bare b(domain, t, true);
    while (!b.matched()) std::this_thread::sleep_for(1ms);
    msg::RobotState m;
    wd::to_message(walking_state(), m);
    msg::JointCommand c;
    for (auto _ : bs) {
      m.step(step++);
      b.w->write(&m);
      if (!b.take(&c)) bs.SkipWithError("no answer");
    }
    m.step(kStop);
    b.w->write(&m);
    std::this_thread::sleep_for(50ms);
  } else {
    wd::DdsSettings s;
    s.domain = domain;
    s.transport = t;
    wd::DdsLink link(s, wd::Side::Simulator);
    while (link.matched_peers() < 1) std::this_thread::sleep_for(1ms);
    RobotState state = walking_state();
    JointCommand cmd;
    msg::RobotState m;
    msg::JointCommand c;
    for (auto _ : bs) {
      state.step = step++;
      wd::to_message(state, m);
      link.write(m);
      if (!link.take(c, 2s) || wd::from_message(c, kJoints, cmd) != wd::SampleCheck::Ok)
        bs.SkipWithError("no answer");
    }
    m.step(kStop);
    link.write(m);
    std::this_thread::sleep_for(50ms);
  }
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
}

void BM_RoundTripLinkShm(benchmark::State& s) { round_trip(s, false, wd::Transport::SharedMemory); }
void BM_RoundTripBareShm(benchmark::State& s) { round_trip(s, true, wd::Transport::SharedMemory); }
void BM_RoundTripLinkUdp(benchmark::State& s) { round_trip(s, false, wd::Transport::Udp); }
void BM_RoundTripBareUdp(benchmark::State& s) { round_trip(s, true, wd::Transport::Udp); }
BENCHMARK(BM_RoundTripBareShm)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkShm)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripBareUdp)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RoundTripLinkUdp)->Iterations(5000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// ---- whole runs: walk_impedance in one process and split over two

double summary_rtf(const std::string& file) {
  std::ifstream f(file);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  const auto p = s.find("\"realtime_factor\": ");
  return p == std::string::npos ? 0 : std::strtod(s.c_str() + p + 19, nullptr);
}

void walk(benchmark::State& bs, const char* transport) {
  const std::string root = WBC_BENCH_SOURCE_DIR, host = WBC_BENCH_HOST;
  const std::string out = "/tmp/wbc_bench_dds_" + std::to_string(getpid());
  double rtf = 0;
  for (auto _ : bs) {
    std::string cmd;
    if (!transport) {
      cmd = "cd " + root + " && " + host + " configs/graphs/walk_impedance.xml --quiet --summary " + out + ".json";
    } else {
      const std::string d = std::to_string(next_domain++);
      cmd = "cd " + root + " && (" + host + " configs/graphs/dist_controller.xml --quiet --set dds.domain=" + d +
            " --set dds.transport=" + transport + " & " + host + " configs/graphs/dist_sim.xml --quiet --set dds.domain=" +
            d + " --set dds.transport=" + transport + " --summary " + out + ".json; wait)";
    }
    if (std::system(cmd.c_str()) != 0) bs.SkipWithError("wbc_host failed");
    rtf = summary_rtf(out + ".json");
  }
  bs.counters["realtime_factor"] = rtf;
}
void BM_WalkInProcess(benchmark::State& s) { walk(s, nullptr); }
void BM_WalkDistributedShm(benchmark::State& s) { walk(s, "shm"); }
void BM_WalkDistributedUdp(benchmark::State& s) { walk(s, "udp"); }
BENCHMARK(BM_WalkInProcess)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WalkDistributedShm)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WalkDistributedUdp)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--echo") {
    wd::Transport t;
    if (!wd::parse_transport(argv[4], t)) return 2;
    if (std::string(argv[2]) == "bare") echo_bare(std::atoi(argv[3]), t);
    echo_link(std::atoi(argv[3]), t);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
