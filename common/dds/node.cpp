#include "dds/node.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "AgentTrajectoryPubSubTypes.h"
#include "DvsTrajectoryPubSubTypes.h"
#include "FormationAssignmentPubSubTypes.h"
#include "FormationShapePubSubTypes.h"
#include "MissionGoalPubSubTypes.h"
#include "OccupancyMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "PointCloudPubSubTypes.h"
#include "SwarmEventPubSubTypes.h"
#include "msgs/validate.hpp"
#include "security/keystore.hpp"
#include "util/env.hpp"

namespace dg::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

template <class M>
struct PubSub;
#define DG_PUBSUB(M)                                                   \
  template <>                                                          \
  struct PubSub<msg::M> {                                              \
    using type = msg::M##PubSubType;                                   \
    static constexpr bool keyed_by_agent = requires_agent_key<msg::M>; \
  };
// Keyed types carry `@key long agent` as their first member.
template <class M>
constexpr bool requires_agent_key = false;
template <>
constexpr bool requires_agent_key<msg::Odometry> = true;
template <>
constexpr bool requires_agent_key<msg::PointCloud> = true;
template <>
constexpr bool requires_agent_key<msg::AgentTrajectory> = true;
DG_PUBSUB(Odometry)
DG_PUBSUB(PointCloud)
DG_PUBSUB(AgentTrajectory)
DG_PUBSUB(DvsTrajectory)
DG_PUBSUB(OccupancyMap)
DG_PUBSUB(SwarmEvent)
DG_PUBSUB(FormationShape)
DG_PUBSUB(FormationAssignment)
DG_PUBSUB(MissionGoal)
#undef DG_PUBSUB

// Fast DDS's own log (its security plugins say why a pair does not match only there) to stderr
// beside the process's log, not to stdout, where `dg-ctl echo` writes its samples. Its warnings at
// --log-level debug or trace, its errors always. Written with fprintf: Fast DDS's log thread can
// outlive spdlog's loggers at exit.
class StderrConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const char* kind = entry.kind == fdds::Log::Error ? "error" : entry.kind == fdds::Log::Warning ? "warning" : "info";
    std::fprintf(stderr, "[fastdds] [%s] %s: %s (%s)\n", kind, entry.context.category ? entry.context.category : "",
                 entry.message.c_str(), entry.context.function ? entry.context.function : "");
  }
};

void route_fastdds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<StderrConsumer>());
    fdds::Log::SetVerbosity(spdlog::get_level() <= spdlog::level::debug ? fdds::Log::Warning : fdds::Log::Error);
  });
}

constexpr const char* kMapFlowController = "dg_map_limiter";
constexpr int kMaxInstances = 1000;  // drones in one mission; every id fits (scenario ids are small)

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

eprosima::fastrtps::Duration_t seconds(double s) { return eprosima::fastrtps::Duration_t(s); }

// The semantics of each topic (design.md §3); transport timing (heartbeats, buffers) comes from the
// profile XML. Writer and reader QoS share these policies, so one function serves both.
template <class Q>
void topic_qos(Topic t, Q& q) {
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  // Instances are drones (the keyed topics), the latest sample of each. Fast DDS's default of 10
  // instances made every writer and reader silently drop the odometry, scans and plans of an 11th.
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = 1;
  q.resource_limits().max_samples = kMaxInstances;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // Bounded types up to 4 MiB: allocate what a sample needs, not its bound.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  q.data_sharing().off();
  switch (t) {
    case Topic::Odometry:
    case Topic::Truth:
    case Topic::Scan:
    // Measured as the project's clouds travel: a lost cloud is superseded, never retransmitted.
    case Topic::LatencyPing:
    case Topic::LatencyPong:
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      break;
    case Topic::SwarmCloud:
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.lifespan().duration = seconds(0.3);
      break;
    case Topic::AgentTrajectory:
      q.deadline().period = seconds(0.5);
      q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
      q.liveliness().lease_duration = seconds(1.0);
      q.liveliness().announcement_period = seconds(0.25);
      break;
    case Topic::SwarmEvent:
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      // Transient local keeps every event for late joiners; 20k events is far beyond a mission.
      q.resource_limits().max_samples = 20000;
      q.resource_limits().max_instances = 1;
      q.resource_limits().max_samples_per_instance = 20000;
      q.resource_limits().allocated_samples = 64;
      break;
    case Topic::OccupancyMap:
    case Topic::FormationShape:
    case Topic::FormationAssignment:
    case Topic::Dvs:
    case Topic::MissionGoal:
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
  }
}

std::mutex g_xml_mutex;

// The builtin plugins of DDS-Security, pointed at the identity's files in the keystore. Fast DDS
// refuses a participant with a bare "initialization error" when one is missing: each is checked
// here first, so that the error names it.
void secure(fdds::DomainParticipantQos& q, const std::string& keystore, const std::string& identity) {
  if (identity.empty())
    throw std::runtime_error("DG_KEYSTORE=" + keystore + " but no DG_IDENTITY: which enrolled participant is this?");
  const security::Keystore ks{keystore};
  auto& p = q.properties().properties();
  const auto file = [&](const char* property, const std::string& path) {
    if (!std::filesystem::exists(path))
      throw std::runtime_error(path + ": missing (" + property + "; dg-keys makes it)");
    p.emplace_back(property, "file://" + std::filesystem::absolute(path).string());
  };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  file("dds.sec.auth.builtin.PKI-DH.identity_ca", ks.identity_ca());
  file("dds.sec.auth.builtin.PKI-DH.identity_certificate", ks.certificate(identity));
  file("dds.sec.auth.builtin.PKI-DH.private_key", ks.private_key(identity));
  // Optional: a keystore copied without its CRL still authenticates, and revokes nothing.
  if (std::filesystem::exists(ks.identity_crl())) file("dds.sec.auth.builtin.PKI-DH.identity_crl", ks.identity_crl());
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  file("dds.sec.access.builtin.Access-Permissions.permissions_ca", ks.permissions_ca());
  file("dds.sec.access.builtin.Access-Permissions.governance", ks.governance());
  file("dds.sec.access.builtin.Access-Permissions.permissions", ks.permissions(identity));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// The partition of a drone's samples on a per-drone topic; readers of every drone use "*".
std::string drone_partition(int id) { return "agent/" + std::to_string(id); }

}  // namespace

std::string profile_path(const std::string& profile) {
  std::vector<std::filesystem::path> tried;
  const char* dir = std::getenv("DG_QOS_DIR");
  if (dir && *dir) tried.emplace_back(dir);
  tried.emplace_back(DG_SOURCE_QOS_DIR);
  tried.emplace_back("/usr/share/deformguide/qos");
  std::string list;
  for (const auto& d : tried) {
    const auto p = d / (profile + ".xml");
    if (std::filesystem::exists(p)) return p.string();
    list += (list.empty() ? "" : ", ") + p.string();
  }
  throw std::runtime_error("QoS profile '" + profile + "' not found (tried " + list + ")");
}

void load_profile(const std::string& profile) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string path = profile_path(profile);
  std::lock_guard<std::mutex> lock(g_xml_mutex);
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot load QoS profile file " + path);
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("dg_" + profile, pqos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(path + ": no <participant profile_name=\"dg_" + profile + "\">");
}

struct ParticipantCore {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  util::MissionClock clock;
  std::string profile;
  int domain = 0;
  int sender = 0;
  bool default_endpoint_qos = false;
  bool secure = false;
  std::mutex mutex;
  std::map<Topic, fdds::Topic*> topic_handles;

  fdds::Topic* topic(Topic t, fdds::TypeSupport type) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = topic_handles.find(t);
    if (it != topic_handles.end()) return it->second;
    const TopicInfo& ti = info(t);
    // The tags bind the C++ type; this checks that the table's name for it is the IDL's.
    if (type.get_type_name() != ti.type)
      throw std::logic_error(std::string("topic ") + ti.name + " carries " + ti.type + ", not " + type.get_type_name());
    if (participant->find_type(ti.type).empty() && type.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(std::string("cannot register type ") + ti.type);
    fdds::Topic* handle = participant->create_topic(ti.name, ti.type, fdds::TOPIC_QOS_DEFAULT);
    if (!handle) throw std::runtime_error(std::string("cannot create topic ") + ti.name);
    topic_handles[t] = handle;
    return handle;
  }

  ~ParticipantCore() {
    if (!participant) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

Participant::Participant(const NodeOptions& options, util::MissionClock clock)
    : core_(std::make_shared<ParticipantCore>()) {
  core_->clock = clock;
  core_->sender = options.sender;
  const std::string endpoint_qos = env_or("DG_ENDPOINT_QOS", "tuned");
  if (endpoint_qos != "tuned" && endpoint_qos != "default")
    throw std::runtime_error("DG_ENDPOINT_QOS=" + endpoint_qos + ": expected tuned or default");
  core_->default_endpoint_qos = options.default_endpoint_qos || endpoint_qos == "default";
  core_->profile = options.profile.empty() ? env_or("DG_PROFILE", "local") : options.profile;
  const std::int64_t domain = options.domain >= 0 ? options.domain : util::env_int("DG_DOMAIN", 0);
  if (domain < 0 || domain > 232) throw std::runtime_error("DDS domain must be in [0, 232]");
  core_->domain = static_cast<int>(domain);
  const bool id_given = options.participant_id >= 0;
  const std::int64_t participant_id = id_given ? options.participant_id : util::env_int("DG_PARTICIPANT_ID", -1);
  if (participant_id < -1 || participant_id >= kParticipantIds)
    throw std::runtime_error(std::string(id_given ? "NodeOptions::participant_id" : "DG_PARTICIPANT_ID") + "=" +
                             std::to_string(participant_id) + ": must be in [0, " +
                             std::to_string(kParticipantIds - 1) + "]");

  // Fast DDS makes a participant a discovery-server client only when ROS_DISCOVERY_SERVER is set;
  // without it the 5g profile would fall back to multicast discovery, which carriers drop: the
  // drones would start and never see each other.
  if (core_->profile == "5g" && env_or("ROS_DISCOVERY_SERVER", "").empty())
    throw std::runtime_error("profile 5g discovers through a discovery server: set ROS_DISCOVERY_SERVER=HOST:PORT");

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  route_fastdds_log();
  load_profile(core_->profile);
  fdds::DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("dg_" + core_->profile, pqos);
  pqos.name(options.name);
  if (participant_id >= 0) pqos.wire_protocol().participant_id = static_cast<std::int32_t>(participant_id);
  // Flow controllers cannot be given in XML on Fast DDS 2.9: the map writer's limiter lives here.
  auto limiter = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
  limiter->name = kMapFlowController;
  limiter->max_bytes_per_period = 250000;  // per 100 ms: 20 Mbit/s, well inside a busy 5G uplink
  limiter->period_ms = 100;
  pqos.flow_controllers().push_back(limiter);
  const std::string keystore = options.keystore.empty() ? env_or("DG_KEYSTORE", "") : options.keystore;
  core_->secure = !keystore.empty();
  if (core_->secure)
    secure(pqos, keystore, options.identity.empty() ? env_or("DG_IDENTITY", "") : options.identity);
  else
    spdlog::info("DDS-Security off (no DG_KEYSTORE): any process on domain {} can read and write every topic",
                 core_->domain);

  core_->participant = factory->create_participant(core_->domain, pqos);
  if (!core_->participant)
    throw std::runtime_error("cannot create DDS participant (profile " + core_->profile + ", domain " +
                             std::to_string(core_->domain) + ")");
  core_->publisher = core_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  core_->subscriber = core_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!core_->publisher || !core_->subscriber) throw std::runtime_error("cannot create DDS publisher/subscriber");
}

Participant::~Participant() = default;

const util::MissionClock& Participant::clock() const { return core_->clock; }
const std::string& Participant::profile() const { return core_->profile; }
int Participant::domain() const { return core_->domain; }
fdds::DomainParticipant* Participant::native() const { return core_->participant; }

// ---------------------------------------------------------------------------------------------
template <class M>
struct Writer<M>::Impl {
  std::shared_ptr<ParticipantCore> core;
  fdds::Publisher* publisher = nullptr;  // the participant's, or the drone's own (its partition)
  fdds::DataWriter* writer = nullptr;
  const TopicInfo* topic = nullptr;  // its row of the table, looked up once
  int sender = 0;
  std::uint64_t seq = 0;
  ~Impl() {
    if (writer) publisher->delete_datawriter(writer);
    if (publisher != core->publisher) core->participant->delete_publisher(publisher);
  }
};

template <class M>
Writer<M>::Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
template <class M>
Writer<M>::~Writer() = default;

template <class M>
bool Writer<M>::write(M& sample, std::optional<std::int64_t> stamp_ns) {
  if constexpr (PubSub<M>::keyed_by_agent)
    if (impl_->topic->per_drone && sample.agent() != impl_->sender)
      throw std::logic_error(std::string("drone ") + std::to_string(impl_->sender) + "'s writer on " +
                             impl_->topic->name + " got a sample of drone " + std::to_string(sample.agent()));
  sample.header().sender(impl_->sender);
  sample.header().seq(++impl_->seq);
  sample.header().stamp_ns(stamp_ns ? *stamp_ns : impl_->core->clock.now_ns());
  return impl_->writer->write(&sample);
}

template <class M>
int Writer<M>::matched_readers() const {
  fdds::PublicationMatchedStatus status;
  impl_->writer->get_publication_matched_status(status);
  return status.current_count;
}

template <class M>
bool Writer<M>::wait_for_readers(int n, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (matched_readers() < n) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

template <class M>
bool Writer<M>::wait_for_acks(std::chrono::milliseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(seconds(1e-3 * static_cast<double>(timeout.count()))) ==
         ReturnCode_t::RETCODE_OK;
}

template <class M>
std::unique_ptr<Writer<M>> Participant::make_writer(Topic t, std::optional<int> sender) {
  fdds::Topic* topic = core_->topic(t, fdds::TypeSupport(new typename PubSub<M>::type()));
  fdds::DataWriterQos qos = core_->publisher->get_default_datawriter_qos();
  if (!core_->default_endpoint_qos) {
    core_->publisher->get_datawriter_qos_from_profile("dg_writer_" + core_->profile, qos);  // optional
    topic_qos(t, qos);
  }
  // Data sharing hands samples over in shared memory past the crypto plugin.
  if (core_->secure) qos.data_sharing().off();
  if (t == Topic::OccupancyMap && !core_->default_endpoint_qos) {
    qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
    qos.publish_mode().flow_controller_name = kMapFlowController;
  }
  auto impl = std::make_unique<typename Writer<M>::Impl>();
  impl->core = core_;
  impl->topic = &info(t);
  impl->sender = sender.value_or(core_->sender);
  impl->publisher = core_->publisher;
  if (info(t).per_drone) {
    if (!sender)
      throw std::logic_error(std::string("a writer on ") + info(t).name + " speaks for one drone: give its id");
    fdds::PublisherQos pub;
    pub.partition().push_back(drone_partition(*sender).c_str());
    impl->publisher = core_->participant->create_publisher(pub);
    if (!impl->publisher) throw std::runtime_error(std::string("cannot create a publisher for ") + info(t).name);
  }
  impl->writer = impl->publisher->create_datawriter(topic, qos);
  if (!impl->writer) throw std::runtime_error(std::string("cannot create writer on ") + info(t).name);
  return std::make_unique<Writer<M>>(std::move(impl));
}

// ---------------------------------------------------------------------------------------------
template <class M>
struct Reader<M>::Impl : fdds::DataReaderListener {
  std::shared_ptr<ParticipantCore> core;
  fdds::Subscriber* subscriber = nullptr;  // the participant's, or one for the drones' partitions
  fdds::DataReader* reader = nullptr;
  Topic topic{};
  std::function<void(const M&)> on_sample;
  std::mutex lost_mutex;
  std::function<void(int)> on_lost;
  std::map<fdds::InstanceHandle_t, int> instance_keys;          // listener thread only
  std::mutex writers_mutex;                                     // liveliness changes come from Fast DDS's event thread
  std::map<fdds::InstanceHandle_t, std::set<int>> writer_keys;  // the keys each writer wrote
  std::atomic<std::uint64_t> accepted{0};
  std::atomic<std::uint64_t> dropped{0};
  mutable std::mutex dropped_mutex;
  std::map<std::string, std::uint64_t> dropped_by;  // msgs::name(Invalid) -> count
  mutable std::mutex delivery_mutex;
  Delivery delivery;

  void on_data_available(fdds::DataReader* r) override {
    M sample;
    fdds::SampleInfo si;
    while (r->take_next_sample(&sample, &si) == ReturnCode_t::RETCODE_OK) {
      if (si.valid_data) {
        msgs::Invalid kind = msgs::Invalid::None;
        const std::string why = msgs::validate(sample, &kind);
        if (!why.empty()) {
          const auto n = ++dropped;
          {
            const std::lock_guard<std::mutex> lock(dropped_mutex);
            ++dropped_by[msgs::name(kind)];
          }
          if (n <= 10 || n % 100 == 0)
            spdlog::warn("dropped invalid sample on {} from sender {}: {} ({} dropped so far)", info(topic).name,
                         sample.header().sender(), why, n);
          continue;
        }
        if constexpr (PubSub<M>::keyed_by_agent) {
          instance_keys[si.instance_handle] = sample.agent();
          const std::lock_guard<std::mutex> lock(writers_mutex);
          writer_keys[si.publication_handle].insert(sample.agent());
        }
        ++accepted;
        {
          const util::MissionClock& clock = core->clock;
          const double late_ms =
              1e-6 * static_cast<double>(clock.to_wall_ns(clock.now_ns() - sample.header().stamp_ns()));
          const std::lock_guard<std::mutex> lock(delivery_mutex);
          delivery.add(sample.header().sender(), sample.header().seq(), late_ms,
                       1e-9 * static_cast<double>(util::MissionClock::wall_ns()));
        }
        on_sample(sample);
      } else if constexpr (PubSub<M>::keyed_by_agent) {
        if (si.instance_state == fdds::ALIVE_INSTANCE_STATE) continue;
        auto it = instance_keys.find(si.instance_handle);
        if (it == instance_keys.end()) continue;
        std::lock_guard<std::mutex> lock(lost_mutex);
        if (on_lost) on_lost(it->second);
      }
    }
  }

  // A killed process never disposes its instances, and Fast DDS 2.9 changes no instance state when
  // a writer's liveliness lapses (only when its participant's lease, seconds later, ends): the keys
  // that writer wrote are lost when its liveliness is.
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    if constexpr (PubSub<M>::keyed_by_agent) {
      if (status.not_alive_count_change <= 0) return;
      std::set<int> keys;
      {
        const std::lock_guard<std::mutex> lock(writers_mutex);
        const auto it = writer_keys.find(status.last_publication_handle);
        if (it == writer_keys.end()) return;
        keys = std::move(it->second);
        writer_keys.erase(it);
      }
      std::lock_guard<std::mutex> lock(lost_mutex);
      if (on_lost)
        for (int key : keys) on_lost(key);
    }
  }

  ~Impl() override {
    if (reader) {
      reader->set_listener(nullptr);
      subscriber->delete_datareader(reader);
    }
    if (subscriber != core->subscriber) core->participant->delete_subscriber(subscriber);
  }
};

template <class M>
Reader<M>::Reader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
template <class M>
Reader<M>::~Reader() = default;
template <class M>
std::uint64_t Reader<M>::accepted() const {
  return impl_->accepted.load();
}
template <class M>
std::uint64_t Reader<M>::dropped() const {
  return impl_->dropped.load();
}
template <class M>
std::map<std::string, std::uint64_t> Reader<M>::dropped_by_reason() const {
  const std::lock_guard<std::mutex> lock(impl_->dropped_mutex);
  return impl_->dropped_by;
}
template <class M>
DeliveryStats Reader<M>::delivery() const {
  const std::lock_guard<std::mutex> lock(impl_->delivery_mutex);
  return impl_->delivery.stats();
}
template <class M>
int Reader<M>::matched_writers() const {
  fdds::SubscriptionMatchedStatus status;
  impl_->reader->get_subscription_matched_status(status);
  return status.current_count;
}
template <class M>
void Reader<M>::on_instance_lost(std::function<void(int)> callback) {
  std::lock_guard<std::mutex> lock(impl_->lost_mutex);
  impl_->on_lost = std::move(callback);
}

template <class M>
std::unique_ptr<Reader<M>> Participant::make_reader(Topic t, std::function<void(const M&)> on_sample,
                                                    const std::vector<int>& drones) {
  fdds::Topic* topic = core_->topic(t, fdds::TypeSupport(new typename PubSub<M>::type()));
  fdds::DataReaderQos qos = core_->subscriber->get_default_datareader_qos();
  if (!core_->default_endpoint_qos) {
    core_->subscriber->get_datareader_qos_from_profile("dg_reader_" + core_->profile, qos);  // optional
    topic_qos(t, qos);
  }
  if (core_->secure) qos.data_sharing().off();
  auto impl = std::make_unique<typename Reader<M>::Impl>();
  impl->core = core_;
  impl->topic = t;
  impl->on_sample = std::move(on_sample);
  impl->subscriber = core_->subscriber;
  if (info(t).per_drone) {
    fdds::SubscriberQos sub;
    if (drones.empty()) sub.partition().push_back("*");
    for (int id : drones) sub.partition().push_back(drone_partition(id).c_str());
    impl->subscriber = core_->participant->create_subscriber(sub);
    if (!impl->subscriber) throw std::runtime_error(std::string("cannot create a subscriber for ") + info(t).name);
  } else if (!drones.empty()) {
    throw std::logic_error(std::string(info(t).name) + " is not a per-drone topic");
  }
  // The listener must be in place before the first sample (transient local data arrives at once).
  impl->reader = impl->subscriber->create_datareader(
      topic, qos, impl.get(), fdds::StatusMask::data_available() << fdds::StatusMask::liveliness_changed());
  if (!impl->reader) throw std::runtime_error(std::string("cannot create reader on ") + info(t).name);
  return std::make_unique<Reader<M>>(std::move(impl));
}

#define DG_INSTANTIATE(M)                                                                                              \
  template class Writer<msg::M>;                                                                                       \
  template class Reader<msg::M>;                                                                                       \
  template std::unique_ptr<Writer<msg::M>> Participant::make_writer<msg::M>(Topic, std::optional<int>);                \
  template std::unique_ptr<Reader<msg::M>> Participant::make_reader<msg::M>(Topic, std::function<void(const msg::M&)>, \
                                                                            const std::vector<int>&);
DG_INSTANTIATE(Odometry)
DG_INSTANTIATE(PointCloud)
DG_INSTANTIATE(AgentTrajectory)
DG_INSTANTIATE(DvsTrajectory)
DG_INSTANTIATE(OccupancyMap)
DG_INSTANTIATE(SwarmEvent)
DG_INSTANTIATE(FormationShape)
DG_INSTANTIATE(FormationAssignment)
DG_INSTANTIATE(MissionGoal)
#undef DG_INSTANTIATE

}  // namespace dg::dds
