#include "px4/link.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <stdexcept>

#include "dds/wire_topic.hpp"
#include "px4/frames.hpp"
#include "px4/validate.hpp"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleStatusPubSubTypes.h"

namespace dg::px4_link {

namespace fdds = eprosima::fastdds::dds;
using px4::Stream;

namespace {

constexpr int kStreams = 5;

// One stream's topic and its endpoint on this side.
struct Endpoint {
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  std::unique_ptr<fdds::DataReaderListener> listener;
  std::atomic<std::uint64_t> accepted{0}, dropped{0};
};

template <class M>
class Listener : public fdds::DataReaderListener {
 public:
  Listener(std::string topic, Endpoint& e, std::function<void(const M&)> handler)
      : topic_(std::move(topic)), e_(e), handler_(std::move(handler)) {}
  void on_data_available(fdds::DataReader* reader) override {
    M m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (const std::string why = px4::problem(m); !why.empty()) {
        const auto n = ++e_.dropped;
        if (n <= 10 || n % 100 == 0)
          spdlog::warn("dropped invalid sample on {}: {} ({} dropped so far)", topic_, why, n);
        continue;
      }
      ++e_.accepted;
      if (handler_) handler_(m);
    }
  }

 private:
  std::string topic_;
  Endpoint& e_;
  std::function<void(const M&)> handler_;
};

}  // namespace

struct Link::Impl {
  fdds::DomainParticipant* participant;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  Side side;
  std::array<Endpoint, kStreams> endpoints;

  Endpoint& at(Stream s) { return endpoints[static_cast<int>(s)]; }
  const Endpoint& at(Stream s) const { return endpoints[static_cast<int>(s)]; }

  template <class PubSub>
  void add(const std::string& ns, Stream s, std::function<void(const typename PubSub::type&)> handler) {
    using M = typename PubSub::type;
    const bool writes = px4::info(s).from_px4 == (side == Side::Autopilot);
    if (side == Side::Monitor && writes) return;
    // As every endpoint of the project's (docs/architecture.md): no data sharing, which Fast DDS
    // would turn on by itself for these plain types between processes of one host (with it on, one
    // mission's drone never got its commands to the emulated PX4 while its heartbeat did).
    const auto common = [](auto& qos) {
      qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.data_sharing().off();
      qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    };
    const ros2::WireName name = px4::wire_name(ns, s);
    Endpoint& e = at(s);
    e.topic = dds::wire_topic(*participant, fdds::TypeSupport(new PubSub()), name.topic, name.type, "PX4's");
    if (writes) {
      fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
      common(qos);
      // PX4's writers keep their last sample for a late reader; the bridge's stream is renewed at
      // every tick, so a late PX4 needs nothing old.
      qos.durability().kind =
          side == Side::Autopilot ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
      // The newest setpoint or heartbeat is all that counts; commands go out two at a time.
      qos.history().depth = s == Stream::Command ? 10 : 1;
      e.writer = publisher->create_datawriter(e.topic, qos);
      if (!e.writer) throw std::runtime_error("cannot create writer on " + name.topic);
    } else {
      fdds::DataReaderQos qos = subscriber->get_default_datareader_qos();
      common(qos);
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      qos.history().depth = 10;
      e.listener = std::make_unique<Listener<M>>(name.topic, e, std::move(handler));
      e.reader = subscriber->create_datareader(e.topic, qos, e.listener.get());
      if (!e.reader) throw std::runtime_error("cannot create reader on " + name.topic);
    }
  }

  template <class M>
  void write(Stream s, const M& m) {
    Endpoint& e = at(s);
    if (!e.writer) throw std::logic_error(std::string("this side of the PX4 link does not write ") + px4::info(s).name);
    e.writer->write(const_cast<M*>(&m));
  }
};

Link::Link(dds::Participant& node, const std::string& ns, Side side, Handlers h) : impl_(std::make_unique<Impl>()) {
  impl_->participant = node.native();
  impl_->side = side;
  // No partition, as PX4's Agent: the DDS names alone tell one vehicle from another.
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!impl_->publisher || !impl_->subscriber) throw std::runtime_error("cannot create the PX4 link's endpoints");
  namespace m = px4_msgs::msg;
  impl_->add<m::VehicleOdometryPubSubType>(ns, Stream::Odometry, std::move(h.odometry));
  impl_->add<m::VehicleStatusPubSubType>(ns, Stream::Status, std::move(h.status));
  impl_->add<m::TrajectorySetpointPubSubType>(ns, Stream::Setpoint, std::move(h.setpoint));
  impl_->add<m::OffboardControlModePubSubType>(ns, Stream::Heartbeat, std::move(h.heartbeat));
  impl_->add<m::VehicleCommandPubSubType>(ns, Stream::Command, std::move(h.command));
}

Link::~Link() {
  for (Endpoint& e : impl_->endpoints) {
    if (e.writer) impl_->publisher->delete_datawriter(e.writer);
    if (e.reader) impl_->subscriber->delete_datareader(e.reader);
  }
  for (Endpoint& e : impl_->endpoints)
    if (e.topic) impl_->participant->delete_topic(e.topic);
  impl_->participant->delete_publisher(impl_->publisher);
  impl_->participant->delete_subscriber(impl_->subscriber);
}

void Link::write(const px4_msgs::msg::VehicleOdometry& m) { impl_->write(Stream::Odometry, m); }
void Link::write(const px4_msgs::msg::VehicleStatus& m) { impl_->write(Stream::Status, m); }
void Link::write(const px4_msgs::msg::TrajectorySetpoint& m) { impl_->write(Stream::Setpoint, m); }
void Link::write(const px4_msgs::msg::OffboardControlMode& m) { impl_->write(Stream::Heartbeat, m); }
void Link::write(const px4_msgs::msg::VehicleCommand& m) { impl_->write(Stream::Command, m); }

int Link::matched(Stream s) const {
  const Endpoint& e = impl_->at(s);
  if (e.writer) {
    fdds::PublicationMatchedStatus st;
    e.writer->get_publication_matched_status(st);
    return st.current_count;
  }
  if (!e.reader) return 0;
  fdds::SubscriptionMatchedStatus st;
  e.reader->get_subscription_matched_status(st);
  return st.current_count;
}

std::uint64_t Link::accepted(Stream s) const { return impl_->at(s).accepted.load(); }
std::uint64_t Link::dropped(Stream s) const { return impl_->at(s).dropped.load(); }

}  // namespace dg::px4_link
