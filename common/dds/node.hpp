#pragma once
// A process's presence on the DDS domain and its typed endpoints. Fast DDS stays behind this
// header: services include it, algorithm code never does.
//
//   dds::Participant node({"dg-paas", msg::SENDER_PAAS});
//   auto out = node.writer(dds::topic::FormationAssignment);  // a Writer<msg::FormationAssignment>
//   auto in = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& e) {...});
//
// Readers validate every sample (msgs/validate.hpp) before the callback sees it; invalid ones are
// dropped, counted and logged. Callbacks run on a DDS thread: guard shared state.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dds/topics.hpp"
#include "dds/delivery.hpp"
#include "util/clock.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}  // namespace eprosima::fastdds::dds

namespace dg::dds {

// Participant ids 0..kParticipantIds-1: local.xml's unicast peers are their ports (maxInitialPeersRange).
constexpr int kParticipantIds = 120;

struct NodeOptions {
  NodeOptions(std::string name_, int sender_) : name(std::move(name_)), sender(sender_) {}
  std::string name;     // participant name, normally the process name
  int sender = 0;       // header.sender of every sample written: agent id or msg::SENDER_*
  std::string profile;  // QoS profile local | lan | 5g; empty: $DG_PROFILE, else "local"
  int domain = -1;      // DDS domain; -1: $DG_DOMAIN, else 0
  // RTPS participant id, which fixes the participant's ports; -1: $DG_PARTICIPANT_ID, else the first
  // free one. dg-launch gives every process its own, never reused: with shared memory a new process
  // on a killed one's port takes its segment over, and the others keep writing into the old one.
  int participant_id = -1;
  // Endpoints with Fast DDS's default QoS instead of the topic table's and the profile's endpoint
  // settings (the participant keeps the profile's transports): dg-latency --qos default compares both.
  // Also on when $DG_ENDPOINT_QOS is `default` (dg-launch --qos default sets it for every process).
  bool default_endpoint_qos = false;
  // DDS-Security (docs/security.md): a keystore made by dg-keys and the enrolled identity this
  // process speaks as (drone-3, ground, operator...). Empty: $DG_KEYSTORE and $DG_IDENTITY. No
  // keystore: a plain participant, which every process on the domain can hear and impersonate.
  std::string keystore;
  std::string identity;
};

// The XML file of a profile: $DG_QOS_DIR/<profile>.xml, else the source tree's deploy/qos, else
// /usr/share/deformguide/qos. Throws std::runtime_error naming what was tried.
std::string profile_path(const std::string& profile);
// Loads the profile's XML and checks it defines <participant profile_name="dg_PROFILE">; throws
// std::runtime_error naming the file otherwise. Creates nothing, so it is safe for any profile.
void load_profile(const std::string& profile);

struct ParticipantCore;
template <class M>
class Writer;
template <class M>
class Reader;

class Participant {
 public:
  // Throws std::runtime_error if the profile is unknown or the participant cannot be created.
  explicit Participant(const NodeOptions& options, util::MissionClock clock = util::MissionClock::from_env());
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // `sender` overrides the participant's sender id (a process hosting several agents). On a
  // per-drone topic (TopicInfo::per_drone) it is required and names the drone the writer speaks for.
  template <class M, Topic T>
  std::unique_ptr<Writer<M>> writer(TopicTag<M, T>, std::optional<int> sender = std::nullopt) {
    return make_writer<M>(T, sender);
  }
  // `drones`: on a per-drone topic, the drones to hear (empty: all); elsewhere it must be empty.
  // The callback's type is not deduced: the topic alone says what it is called with.
  template <class M, Topic T>
  std::unique_ptr<Reader<M>> reader(TopicTag<M, T>,
                                    std::function<void(const typename TopicTag<M, T>::Message&)> on_sample,
                                    const std::vector<int>& drones = {}) {
    return make_reader<M>(T, std::move(on_sample), drones);
  }

  const util::MissionClock& clock() const;
  const std::string& profile() const;
  int domain() const;
  // The Fast DDS participant, for endpoints of types outside the topic table: dg-ros2 writes ROS 2
  // messages by ROS 2's names and QoS, and does so here so that they leave on this participant's
  // profile, domain and id rather than on a second participant's.
  eprosima::fastdds::dds::DomainParticipant* native() const;

 private:
  // Defined, with Fast DDS, in node.cpp for every message type.
  template <class M>
  std::unique_ptr<Writer<M>> make_writer(Topic topic, std::optional<int> sender);
  template <class M>
  std::unique_ptr<Reader<M>> make_reader(Topic topic, std::function<void(const M&)> on_sample,
                                         const std::vector<int>& drones);

  std::shared_ptr<ParticipantCore> core_;
};

template <class M>
class Writer {
 public:
  ~Writer();
  // Fills header (sender, next seq, mission time now, or `stamp_ns`: when what it says was measured,
  // as dg-px4 stamps PX4's odometry) and publishes. Reliable topics may block up to 100 ms when the
  // reader side is behind; false means the sample was not accepted.
  bool write(M& sample, std::optional<std::int64_t> stamp_ns = std::nullopt);
  int matched_readers() const;
  // True once at least n readers are matched (discovery done), false on timeout or stop.
  bool wait_for_readers(int n, std::chrono::milliseconds timeout) const;
  // Reliable topics: true once every matched reader acknowledged every sample written so far.
  bool wait_for_acks(std::chrono::milliseconds timeout) const;

  struct Impl;
  explicit Writer(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

template <class M>
class Reader {
 public:
  ~Reader();
  std::uint64_t accepted() const;                                  // valid samples handed to the callback
  std::uint64_t dropped() const;                                   // invalid samples rejected
  std::map<std::string, std::uint64_t> dropped_by_reason() const;  // by msgs::name(Invalid)
  // How the valid samples arrived: losses from each sender's seq, latency from its stamp.
  DeliveryStats delivery() const;
  int matched_writers() const;
  // Keyed topics: called with the key (agent id) of an instance whose writer lost liveliness or was
  // disposed; used to detect a drone that went silent.
  void on_instance_lost(std::function<void(int key)> callback);

  struct Impl;
  explicit Reader(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dg::dds
