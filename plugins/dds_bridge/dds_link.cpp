#include "dds_link.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <stdexcept>

#include "wbc/msg/ControllerStatusPubSubTypes.h"
#include "wbc/msg/JointCommandPubSubTypes.h"
#include "wbc/msg/RobotStatePubSubTypes.h"
#include "wbc/msg/SimControlPubSubTypes.h"

namespace wbc::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds t) {
  if (t.count() <= 0) return {0, 0};
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(t);
  return {static_cast<int32_t>(s.count()), static_cast<uint32_t>((t - s).count())};
}

// One topic: this side either writes it or reads it.
struct Endpoint {
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  bool take(void* sample, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    fdds::SampleInfo info;
    for (;;) {
      // Samples without data (a writer that went away) are skipped.
      while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) return true;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left.count() <= 0 || !reader->wait_for_unread_message(duration(left))) {
        while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data) return true;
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
  Endpoint state, command, status, control;

  ~Impl() {
    if (!participant) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

DdsLink::DdsLink(const DdsSettings& s, Side side) : impl_(std::make_unique<Impl>()) {
  if (std::string err = s.check(); !err.empty()) throw std::runtime_error(err);
  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  pq.name(side == Side::Simulator ? "wbc_simulator" : side == Side::Controller ? "wbc_controller" : "wbc_tool");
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
  const auto rel = s.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  wq.reliability().kind = rq.reliability().kind = rel;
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

  auto make = [&](Endpoint& e, fdds::TopicDataType* type, const char* name, bool we_write, bool we_read) {
    fdds::TypeSupport ts(type);
    ts.register_type(m.participant);
    e.topic = m.participant->create_topic(s.prefix + "/" + name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!e.topic) throw std::runtime_error(std::string("Fast DDS cannot create topic ") + name);
    if (we_write && !(e.writer = m.publisher->create_datawriter(e.topic, wq)))
      throw std::runtime_error(std::string("Fast DDS cannot create a writer on ") + name);
    if (we_read && !(e.reader = m.subscriber->create_datareader(e.topic, rq)))
      throw std::runtime_error(std::string("Fast DDS cannot create a reader on ") + name);
  };
  const bool sim = side == Side::Simulator, ctrl = side == Side::Controller;
  make(m.state, new msg::RobotStatePubSubType(), "robot_state", sim, ctrl);
  make(m.command, new msg::JointCommandPubSubType(), "joint_command", ctrl, sim);
  make(m.status, new msg::ControllerStatusPubSubType(), "controller_status", ctrl, sim);
  make(m.control, new msg::SimControlPubSubType(), "sim_control", !ctrl, !(side == Side::Tool));
}

DdsLink::~DdsLink() = default;

bool DdsLink::write(msg::RobotState& x) { return impl_->state.writer && impl_->state.writer->write(&x); }
bool DdsLink::write(msg::JointCommand& x) { return impl_->command.writer && impl_->command.writer->write(&x); }
bool DdsLink::write(msg::ControllerStatus& x) { return impl_->status.writer && impl_->status.writer->write(&x); }
bool DdsLink::write(msg::SimControl& x) { return impl_->control.writer && impl_->control.writer->write(&x); }

bool DdsLink::take(msg::RobotState& x, std::chrono::nanoseconds t) { return impl_->state.reader && impl_->state.take(&x, t); }
bool DdsLink::take(msg::JointCommand& x, std::chrono::nanoseconds t) { return impl_->command.reader && impl_->command.take(&x, t); }
bool DdsLink::take(msg::ControllerStatus& x, std::chrono::nanoseconds t) { return impl_->status.reader && impl_->status.take(&x, t); }
bool DdsLink::take(msg::SimControl& x, std::chrono::nanoseconds t) { return impl_->control.reader && impl_->control.take(&x, t); }

int DdsLink::matched_peers() const {
  for (const Endpoint* e : {&impl_->state, &impl_->command, &impl_->control}) {
    if (!e->writer) continue;
    fdds::PublicationMatchedStatus st;
    e->writer->get_publication_matched_status(st);
    return st.current_count;
  }
  return 0;
}

void DdsLink::flush(std::chrono::nanoseconds timeout) {
  for (Endpoint* e : {&impl_->state, &impl_->command, &impl_->status, &impl_->control})
    if (e->writer) e->writer->wait_for_acknowledgments(duration(timeout));
}

}  // namespace wbc::dds
