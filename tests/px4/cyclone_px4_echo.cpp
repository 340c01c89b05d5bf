// cyclone-px4-echo DOMAIN SECONDS NAMESPACE: subscribes with Cyclone DDS, a second vendor, to one
// vehicle's PX4 topics by the names, type names and reader QoS of PX4's uXRCE-DDS client (best
// effort, volatile), and prints for SECONDS one line per sample and per writer it discovers: what
// dg-px4 writes to PX4 (fmu/in) and what the emulated PX4 writes (fmu/out). test_px4_wire reads it.
//
// idlc names a type by its IDL scope (px4_msgs::msg::TrajectorySetpoint); the wire name has a dds_
// module and a trailing _, so each generated descriptor is copied with that name, as PX4's Agent
// and a ROS 2 rmw name theirs.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "px4_msgs/msg/VehicleStatus.h"

namespace {

struct Subscription {
  dds_entity_t reader;
  std::function<void(const void*)> print;
};

dds_entity_t participant;
std::deque<dds_topic_descriptor_t> descriptors;  // kept for as long as their topics
std::vector<Subscription> subscriptions;

void subscribe(const dds_topic_descriptor_t& generated, const char* wire_type, const std::string& wire_topic,
               std::function<void(const void*)> print) {
  const dds_topic_descriptor_t& d = descriptors.emplace_back(dds_topic_descriptor_t{
      generated.m_size, generated.m_align, generated.m_flagset, generated.m_nkeys, wire_type, generated.m_keys,
      generated.m_nops, generated.m_ops, generated.m_meta, generated.type_information, generated.type_mapping,
      generated.restrict_data_representation});
  const dds_entity_t topic = dds_create_topic(participant, &d, wire_topic.c_str(), nullptr, nullptr);
  if (topic < 0) {
    std::fprintf(stderr, "cyclone-px4-echo: cannot create topic %s: %s\n", wire_topic.c_str(), dds_strretcode(topic));
    std::exit(1);
  }
  // PX4's readers: a reliable or partitioned writer would still match; what matters is that the
  // bridge's writers match these.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) {
    std::fprintf(stderr, "cyclone-px4-echo: cannot create reader on %s: %s\n", wire_topic.c_str(),
                 dds_strretcode(reader));
    std::exit(1);
  }
  subscriptions.push_back({reader, std::move(print)});
}

void take(dds_entity_t reader, const std::function<void(const void*)>& print) {
  void* samples[16] = {nullptr};
  dds_sample_info_t infos[16];
  const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
  for (dds_return_t i = 0; i < n; ++i)
    if (infos[i].valid_data) print(samples[i]);
  if (n > 0) dds_return_loan(reader, samples, n);
}

void print_setpoint(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_TrajectorySetpoint*>(sample);
  std::printf("setpoint t=%llu x=%.4f y=%.4f z=%.4f vx=%.4f vy=%.4f vz=%.4f ax=%.4f jx=%.4f yaw=%.4f yawspeed=%.4f\n",
              static_cast<unsigned long long>(m.timestamp), m.position[0], m.position[1], m.position[2], m.velocity[0],
              m.velocity[1], m.velocity[2], m.acceleration[0], m.jerk[0], m.yaw, m.yawspeed);
}

void print_heartbeat(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_OffboardControlMode*>(sample);
  std::printf("heartbeat t=%llu position=%d velocity=%d acceleration=%d attitude=%d body_rate=%d\n",
              static_cast<unsigned long long>(m.timestamp), m.position, m.velocity, m.acceleration, m.attitude,
              m.body_rate);
}

void print_command(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_VehicleCommand*>(sample);
  std::printf(
      "command command=%u param1=%.1f param2=%.1f param3=%.1f target_system=%u target_component=%u external=%d\n",
      m.command, m.param1, m.param2, m.param3, m.target_system, m.target_component, m.from_external);
}

void print_odometry(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_VehicleOdometry*>(sample);
  std::printf("odometry frame=%u velocity_frame=%u x=%.4f y=%.4f z=%.4f qw=%.4f qz=%.4f\n", m.pose_frame,
              m.velocity_frame, m.position[0], m.position[1], m.position[2], m.q[0], m.q[3]);
}

void print_status(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_VehicleStatus*>(sample);
  std::printf("status arming_state=%u nav_state=%u failsafe=%d system_id=%u\n", m.arming_state, m.nav_state, m.failsafe,
              m.system_id);
}

// How each writer was discovered: its type name and the QoS it offers on the wire.
void print_writer(const void* sample) {
  const auto& e = *static_cast<const dds_builtintopic_endpoint_t*>(sample);
  if (std::string(e.topic_name).rfind("rt/", 0) != 0) return;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_qget_reliability(e.qos, &reliability, &blocking);
  dds_qget_durability(e.qos, &durability);
  std::printf("writer topic=%s type=%s reliable=%d transient_local=%d\n", e.topic_name, e.type_name,
              reliability == DDS_RELIABILITY_RELIABLE ? 1 : 0, durability == DDS_DURABILITY_TRANSIENT_LOCAL ? 1 : 0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cyclone-px4-echo DOMAIN SECONDS NAMESPACE\n");
    return 2;
  }
  participant = dds_create_participant(static_cast<dds_domainid_t>(std::atoi(argv[1])), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "cyclone-px4-echo: cannot create a participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  const std::string fmu = "rt/" + std::string(argv[3]) + "/fmu/";
  subscribe(px4_msgs_msg_TrajectorySetpoint_desc, "px4_msgs::msg::dds_::TrajectorySetpoint_",
            fmu + "in/trajectory_setpoint", print_setpoint);
  subscribe(px4_msgs_msg_OffboardControlMode_desc, "px4_msgs::msg::dds_::OffboardControlMode_",
            fmu + "in/offboard_control_mode", print_heartbeat);
  subscribe(px4_msgs_msg_VehicleCommand_desc, "px4_msgs::msg::dds_::VehicleCommand_", fmu + "in/vehicle_command",
            print_command);
  subscribe(px4_msgs_msg_VehicleOdometry_desc, "px4_msgs::msg::dds_::VehicleOdometry_", fmu + "out/vehicle_odometry",
            print_odometry);
  subscribe(px4_msgs_msg_VehicleStatus_desc, "px4_msgs::msg::dds_::VehicleStatus_", fmu + "out/vehicle_status_v1",
            print_status);
  const dds_entity_t writers = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (writers < 0) {
    std::fprintf(stderr, "cyclone-px4-echo: cannot read DCPSPublication: %s\n", dds_strretcode(writers));
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[2]));
  while (std::chrono::steady_clock::now() < end) {
    take(writers, print_writer);
    for (const auto& s : subscriptions) take(s.reader, s.print);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  dds_delete(participant);
  return 0;
}
