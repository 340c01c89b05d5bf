#pragma once
// The body of a second vendor's echo tool (cyclone-echo, cyclone-px4-echo): Cyclone DDS readers of
// topics by their wire names, type names and the QoS of the side they stand in for, printing one
// line per sample, and one per writer discovered with the QoS it offers ("writer topic=... type=...
// reliable= volatile= transient_local= partitions="), for echo_lines.hpp to read back.
//
// Cyclone's idlc names a type by its IDL scope (nav_msgs::msg::Odometry); the ROS 2 naming on the
// wire has a dds_ module and a trailing _ (nav_msgs::msg::dds_::Odometry_), so each generated
// descriptor is copied with that name, as a ROS 2 rmw and PX4's Agent name theirs.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace dg::test {

class CycloneEcho {
 public:
  using Print = std::function<void(const void*)>;

  CycloneEcho(std::string tool, int domain) : tool_(std::move(tool)) {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (participant_ < 0) fail("cannot create a participant", participant_);
  }
  ~CycloneEcho() { dds_delete(participant_); }

  // reliable: ROS 2's default readers; else best effort, as PX4's. Volatile, keep last 10.
  void subscribe(const dds_topic_descriptor_t& generated, const char* wire_type, const std::string& wire_topic,
                 bool reliable, Print print) {
    const dds_topic_descriptor_t& d = descriptors_.emplace_back(dds_topic_descriptor_t{
        generated.m_size, generated.m_align, generated.m_flagset, generated.m_nkeys, wire_type, generated.m_keys,
        generated.m_nops, generated.m_ops, generated.m_meta, generated.type_information, generated.type_mapping,
        generated.restrict_data_representation});
    const dds_entity_t topic = dds_create_topic(participant_, &d, wire_topic.c_str(), nullptr, nullptr);
    if (topic < 0) fail("cannot create topic " + wire_topic, topic);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
    const dds_entity_t reader = dds_create_reader(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (reader < 0) fail("cannot create reader on " + wire_topic, reader);
    subscriptions_.push_back({reader, std::move(print)});
  }

  // Prints "ready", then every sample and writer for `seconds`.
  void run(double seconds) {
    const dds_entity_t writers = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    if (writers < 0) fail("cannot read DCPSPublication", writers);
    std::printf("ready\n");
    std::fflush(stdout);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      take(writers, print_writer);
      for (const auto& s : subscriptions_) take(s.reader, s.print);
      std::fflush(stdout);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  struct Subscription {
    dds_entity_t reader;
    Print print;
  };

  [[noreturn]] void fail(const std::string& what, dds_return_t code) const {
    std::fprintf(stderr, "%s: %s: %s\n", tool_.c_str(), what.c_str(), dds_strretcode(code));
    std::exit(1);
  }

  static void take(dds_entity_t reader, const Print& print) {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data) print(samples[i]);
    if (n > 0) dds_return_loan(reader, samples, n);
  }

  static void print_writer(const void* sample) {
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
    std::printf("writer topic=%s type=%s reliable=%d volatile=%d transient_local=%d partitions=%u\n", e.topic_name,
                e.type_name, reliability == DDS_RELIABILITY_RELIABLE ? 1 : 0,
                durability == DDS_DURABILITY_VOLATILE ? 1 : 0, durability == DDS_DURABILITY_TRANSIENT_LOCAL ? 1 : 0,
                partitions);
  }

  std::string tool_;
  dds_entity_t participant_ = 0;
  std::deque<dds_topic_descriptor_t> descriptors_;  // kept for as long as their topics
  std::vector<Subscription> subscriptions_;
};

}  // namespace dg::test
