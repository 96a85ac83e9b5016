#include "dds_link.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <sched.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "wbc/msg/ControllerStatusPubSubTypes.h"
#include "wbc/msg/JointCommandPubSubTypes.h"
#include "wbc/msg/RobotStatePubSubTypes.h"
#include "wbc/msg/SimControlPubSubTypes.h"
#include "wbc/msg/WalkCommandPubSubTypes.h"

namespace wbc::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds t) {
  if (t.count() <= 0) return {0, 0};
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(t);
  return {static_cast<int32_t>(s.count()), static_cast<uint32_t>((t - s).count())};
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Counts arrivals, in Fast DDS's receive thread, for a spinning take to watch.
struct Arrivals : fdds::DataReaderListener {
  std::atomic<unsigned> count{0};
  void on_data_available(fdds::DataReader*) override { count.fetch_add(1, std::memory_order_release); }
};

// Counts the readers a writer is matched with, kept by Fast DDS's discovery thread.
struct Matches : fdds::DataWriterListener {
  std::atomic<int> current{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    current.store(s.current_count, std::memory_order_release);
  }
};

// One topic: this side either writes it or reads it.
struct Endpoint {
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  Arrivals arrivals;
  Matches matches;
  // A best-effort writer writes only once matched: nobody would get the sample, and Fast DDS 2.9
  // then never completes a match that was under way (seen 10 times in 10: the writer stayed
  // unmatched for 25 s; waiting for the match first, it came within 55 ms every time).
  bool best_effort = false;
  bool write(void* sample) {
    if (!writer) return false;
    if (best_effort && matches.current.load(std::memory_order_acquire) == 0) {
      // The listener may lag the status matched_peers() reads: ask the status before giving up.
      fdds::PublicationMatchedStatus st;
      writer->get_publication_matched_status(st);
      if (st.current_count == 0) return false;
    }
    return writer->write(sample);
  }
  bool own(const fdds::SampleInfo& info) const {
    return writer && info.sample_identity.writer_guid() == writer->guid();
  }
  bool take(void* sample, std::chrono::nanoseconds timeout, bool spin) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    fdds::SampleInfo info;
    for (;;) {
      const unsigned seen = arrivals.count.load(std::memory_order_acquire);
      // Samples without data (a writer that went away) are skipped, and so are this side's own
      // (it writes and reads the control topic).
      while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data && !own(info)) return true;
      if (spin) {
        // Busy-waits without system calls: a Fast DDS thread woken on this CPU preempts the
        // spinner (the scheduler favours a thread that slept). A yield now and then lets other
        // threads of the machine run should that not happen.
        for (unsigned round = 1; arrivals.count.load(std::memory_order_acquire) == seen; ++round) {
          if (std::chrono::steady_clock::now() >= deadline) return false;
          for (int i = 0; i < 64; ++i) cpu_relax();
          if (round % 32 == 0) sched_yield();
        }
        continue;
      }
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left.count() <= 0 || !reader->wait_for_unread_message(duration(left))) {
        while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data && !own(info)) return true;
        return false;
      }
    }
  }
};

}  // namespace

struct DdsLink::Impl {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  Endpoint state, command, status, control, summary, walk;
  bool spin_mode = false, spinning = false;

  ~Impl() {
    if (!participant) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

namespace {

bool pin_this_thread(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0;
}

// Fast DDS's threads inherit the affinity of the thread that creates the participant and its
// entities: pin that one to io_cpu while they are made, then to cpu (or back as it was).
class Affinity {
 public:
  Affinity(int cpu, int io_cpu) : cpu_(cpu) {
    sched_getaffinity(0, sizeof before_, &before_);
    const int io = io_cpu >= 0 ? io_cpu : cpu;
    if (io >= 0 && !pin_this_thread(io)) throw std::runtime_error("cannot pin Fast DDS's threads to CPU " + std::to_string(io));
  }
  ~Affinity() {
    if (cpu_ >= 0) pin_this_thread(cpu_);
    else sched_setaffinity(0, sizeof before_, &before_);
  }

 private:
  int cpu_;
  cpu_set_t before_;
};

}  // namespace

DdsLink::DdsLink(const DdsSettings& s, Side side) : impl_(std::make_unique<Impl>()) {
  if (std::string err = s.check(); !err.empty()) throw std::runtime_error(err);
  Affinity affinity(s.cpu, s.io_cpu);
  impl_->spin_mode = s.wait == Wait::Spin;
  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  pq.name(side == Side::Simulator ? "wbc_simulator" : side == Side::Controller ? "wbc_controller" : "wbc_tool");
  // Discovery retried often: a participant announces itself 10 times 50 ms apart, then every 0.5 s
  // (Fast DDS: 5 times 100 ms, then every 3 s). An announcement lost under load (a second wbc_simctl
  // seen by only one of two peers for 10 s, on a loaded 2-core machine) is repaired in 0.5 s, not 3.
  auto& disc = pq.wire_protocol().builtin.discovery_config;
  disc.initial_announcements.count = 10;
  disc.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 50'000'000);
  disc.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 500'000'000);
  pq.transport().use_builtin_transports = false;
  if (s.transport == Transport::SharedMemory)
    pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  else
    pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  Impl& m = *impl_;
  m.participant = fdds::DomainParticipantFactory::get_instance()->create_participant(s.domain, pq);
  if (!m.participant)
    throw std::runtime_error("Fast DDS cannot create a participant on domain " + std::to_string(s.domain) +
                             " with transport " + to_string(s.transport));
  m.publisher = m.participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  m.subscriber = m.participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!m.publisher || !m.subscriber) throw std::runtime_error("Fast DDS cannot create a publisher / subscriber");

  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  wq.reliability().kind = rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.history().kind = rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = rq.history().depth = s.history;
  // A late joiner (either process may start first, a controller may re-join) gets the last sample.
  wq.durability().kind = rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  // No data-sharing delivery (Fast DDS turns it on by itself for bounded types on one host): its
  // shared segments' mutexes stay locked when a peer dies holding them, and the survivor then
  // blocks in write() for seconds or aborts at exit (boost interprocess_exception) — both seen
  // with SIGKILLed peers, over UDP too.
  wq.data_sharing().off();
  // A sample lost before its reader matched is repaired at the next heartbeat: 3 s by default.
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  rq.data_sharing().off();

  // The lockstep streams: the configured reliability (a reliable writer costs ~50 µs more per
  // round trip here, and allocates inside Fast DDS on every sample).
  fdds::DataWriterQos lwq = wq;
  fdds::DataReaderQos lrq = rq;
  if (!s.reliable) lwq.reliability().kind = lrq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;

  fdds::TypeSupport status_type(new msg::ControllerStatusPubSubType());
  status_type.register_type(m.participant);
  auto make = [&](Endpoint& e, fdds::TypeSupport ts, const char* name, bool we_write, bool we_read, bool lockstep) {
    ts.register_type(m.participant);
    e.topic = m.participant->create_topic(s.prefix + "/" + name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!e.topic) throw std::runtime_error(std::string("Fast DDS cannot create topic ") + name);
    e.best_effort = lockstep && !s.reliable;
    if (we_write && !(e.writer = m.publisher->create_datawriter(e.topic, lockstep ? lwq : wq, &e.matches)))
      throw std::runtime_error(std::string("Fast DDS cannot create a writer on ") + name);
    if (we_read && !(e.reader = m.subscriber->create_datareader(e.topic, lockstep ? lrq : rq,
                                                                m.spin_mode ? &e.arrivals : nullptr)))
      throw std::runtime_error(std::string("Fast DDS cannot create a reader on ") + name);
  };
  const bool sim = side == Side::Simulator, ctrl = side == Side::Controller;
  make(m.state, fdds::TypeSupport(new msg::RobotStatePubSubType()), "robot_state", sim, ctrl, true);
  make(m.command, fdds::TypeSupport(new msg::JointCommandPubSubType()), "joint_command", ctrl, sim, true);
  make(m.status, status_type, "controller_status", ctrl, sim, true);
  make(m.control, fdds::TypeSupport(new msg::SimControlPubSubType()), "sim_control", !ctrl, !(side == Side::Tool), false);
  make(m.summary, status_type, "controller_summary", ctrl, sim, false);
  make(m.walk, fdds::TypeSupport(new msg::WalkCommandPubSubType()), "walk_command", side == Side::Tool, ctrl, false);
}

DdsLink::~DdsLink() = default;

bool DdsLink::write(msg::RobotState& x) { return impl_->state.write(&x); }
bool DdsLink::write(msg::JointCommand& x) { return impl_->command.write(&x); }
bool DdsLink::write(msg::ControllerStatus& x) { return impl_->status.write(&x); }
bool DdsLink::write(msg::SimControl& x) { return impl_->control.write(&x); }
bool DdsLink::write(msg::WalkCommand& x) { return impl_->walk.write(&x); }

bool DdsLink::write_summary(msg::ControllerStatus& x) { return impl_->summary.write(&x); }

bool DdsLink::take(msg::RobotState& x, std::chrono::nanoseconds t) {
  return impl_->state.reader && impl_->state.take(&x, t, impl_->spinning);
}
bool DdsLink::take(msg::JointCommand& x, std::chrono::nanoseconds t) {
  return impl_->command.reader && impl_->command.take(&x, t, impl_->spinning);
}
bool DdsLink::take(msg::ControllerStatus& x, std::chrono::nanoseconds t) {
  return impl_->status.reader && impl_->status.take(&x, t, false);
}
bool DdsLink::take(msg::SimControl& x, std::chrono::nanoseconds t) {
  return impl_->control.reader && impl_->control.take(&x, t, false);
}
bool DdsLink::take(msg::WalkCommand& x, std::chrono::nanoseconds t) {
  return impl_->walk.reader && impl_->walk.take(&x, t, false);
}
bool DdsLink::take_summary(msg::ControllerStatus& x, std::chrono::nanoseconds t) {
  return impl_->summary.reader && impl_->summary.take(&x, t, false);
}

void DdsLink::spinning(bool on) { impl_->spinning = on && impl_->spin_mode; }

int DdsLink::matched_peers() const {
  for (const Endpoint* e : {&impl_->state, &impl_->command, &impl_->control}) {
    if (!e->writer) continue;
    fdds::PublicationMatchedStatus st;
    e->writer->get_publication_matched_status(st);
    return st.current_count;
  }
  return 0;
}

int DdsLink::matched_walk_readers() const {
  if (!impl_->walk.writer) return 0;
  fdds::PublicationMatchedStatus st;
  impl_->walk.writer->get_publication_matched_status(st);
  return st.current_count;
}

bool DdsLink::wait_for_peers(int n, std::chrono::nanoseconds timeout, const std::function<bool()>& give_up) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (matched_peers() < n) {
    if (std::chrono::steady_clock::now() > until || (give_up && give_up())) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

void DdsLink::flush(std::chrono::nanoseconds timeout) {
  for (Endpoint* e : {&impl_->state, &impl_->command, &impl_->status, &impl_->control, &impl_->summary, &impl_->walk})
    if (e->writer) e->writer->wait_for_acknowledgments(duration(timeout));
}

}  // namespace wbc::dds
