// cyclone-echo DOMAIN SECONDS DRONE...: subscribes with Cyclone DDS, a second vendor, to dg-ros2's
// mirrors by their ROS 2 names, type names and default QoS, and prints for SECONDS one line per sample
// and per writer it discovers. Stands in for a ROS 2 node (test_ros2_wire.cpp reads its output).
//
// Cyclone's idlc names a type by its IDL scope (nav_msgs::msg::Odometry); ROS 2's wire name has a
// dds_ module and a trailing _ (nav_msgs::msg::dds_::Odometry_), so each generated descriptor is
// copied with that name, as a ROS 2 rmw does for its own types.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/Path.h"
#include "sensor_msgs/msg/PointCloud2.h"
#include "visualization_msgs/msg/MarkerArray.h"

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
    std::fprintf(stderr, "cyclone-echo: cannot create topic %s: %s\n", wire_topic.c_str(), dds_strretcode(topic));
    std::exit(1);
  }
  // ROS 2's default QoS: a best-effort or partitioned writer would not match this reader.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) {
    std::fprintf(stderr, "cyclone-echo: cannot create reader on %s: %s\n", wire_topic.c_str(), dds_strretcode(reader));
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

void print_odometry(int drone, const void* sample) {
  const auto& m = *static_cast<const nav_msgs_msg_Odometry*>(sample);
  const auto& p = m.pose.pose;
  const auto& v = m.twist.twist.linear;
  std::printf(
      "odom drone=%d sec=%d nanosec=%u frame=%s child=%s x=%.6f y=%.6f z=%.6f qz=%.6f qw=%.6f vx=%.6f "
      "vy=%.6f vz=%.6f\n",
      drone, m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id, m.child_frame_id, p.position.x,
      p.position.y, p.position.z, p.orientation.z, p.orientation.w, v.x, v.y, v.z);
}

void print_path(int drone, const void* sample) {
  const auto& m = *static_cast<const nav_msgs_msg_Path*>(sample);
  const auto& poses = m.poses;
  if (poses._length == 0) return;
  std::printf("path drone=%d frame=%s poses=%u first_x=%.6f last_x=%.6f\n", drone, m.header.frame_id, poses._length,
              poses._buffer[0].pose.position.x, poses._buffer[poses._length - 1].pose.position.x);
}

void print_cloud(const void* sample) {
  const auto& m = *static_cast<const sensor_msgs_msg_PointCloud2*>(sample);
  std::string fields;
  for (uint32_t i = 0; i < m.fields._length; ++i) {
    const auto& f = m.fields._buffer[i];
    fields += (i ? "," : "") + std::string(f.name) + ":" + std::to_string(f.offset) + ":" + std::to_string(f.datatype) +
              ":" + std::to_string(f.count);
  }
  std::printf("map frame=%s height=%u width=%u point_step=%u row_step=%u bytes=%u dense=%d fields=%s\n",
              m.header.frame_id, m.height, m.width, m.point_step, m.row_step, m.data._length, m.is_dense ? 1 : 0,
              fields.c_str());
}

void print_markers(const void* sample) {
  const auto& m = *static_cast<const visualization_msgs_msg_MarkerArray*>(sample);
  int slots = 0;
  for (uint32_t i = 0; i < m.markers._length; ++i) slots += std::string(m.markers._buffer[i].ns) == "slots";
  std::printf("formation markers=%u slots=%d\n", m.markers._length, slots);
}

// How each writer of a mirror was discovered: its type name and the QoS it offers on the wire.
void print_writer(const void* sample) {
  const auto& e = *static_cast<const dds_builtintopic_endpoint_t*>(sample);
  if (std::string(e.topic_name).rfind("rt/", 0) != 0) return;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  uint32_t partitions = 0;
  char** names = nullptr;
  dds_qget_reliability(e.qos, &reliability, &blocking);
  dds_qget_durability(e.qos, &durability);
  if (dds_qget_partition(e.qos, &partitions, &names)) {
    for (uint32_t i = 0; i < partitions; ++i) dds_free(names[i]);
    dds_free(names);
  }
  std::printf("writer topic=%s type=%s reliable=%d volatile=%d partitions=%u\n", e.topic_name, e.type_name,
              reliability == DDS_RELIABILITY_RELIABLE ? 1 : 0, durability == DDS_DURABILITY_VOLATILE ? 1 : 0,
              partitions);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: cyclone-echo DOMAIN SECONDS DRONE...\n");
    return 2;
  }
  participant = dds_create_participant(static_cast<dds_domainid_t>(std::atoi(argv[1])), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "cyclone-echo: cannot create a participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  for (int i = 3; i < argc; ++i) {
    const int drone = std::atoi(argv[i]);
    const std::string prefix = "rt/dg/drone_" + std::to_string(drone);
    subscribe(nav_msgs_msg_Odometry_desc, "nav_msgs::msg::dds_::Odometry_", prefix + "/odom",
              [drone](const void* s) { print_odometry(drone, s); });
    subscribe(nav_msgs_msg_Path_desc, "nav_msgs::msg::dds_::Path_", prefix + "/path",
              [drone](const void* s) { print_path(drone, s); });
  }
  subscribe(sensor_msgs_msg_PointCloud2_desc, "sensor_msgs::msg::dds_::PointCloud2_", "rt/dg/map", print_cloud);
  subscribe(visualization_msgs_msg_MarkerArray_desc, "visualization_msgs::msg::dds_::MarkerArray_", "rt/dg/formation",
            print_markers);
  const dds_entity_t writers = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (writers < 0) {
    std::fprintf(stderr, "cyclone-echo: cannot read DCPSPublication: %s\n", dds_strretcode(writers));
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
