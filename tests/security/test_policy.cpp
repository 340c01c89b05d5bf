// The roles policy and the permissions made from it: the XML a drone gets, what a bad policy file
// is told, and that the shipped policy names the topic table's topics as the table travels them.
#include <gtest/gtest.h>

#include <set>

#include "dds/topics.hpp"
#include "security/policy.hpp"
#include "util/yaml.hpp"

namespace dg::security {
namespace {

const char* kSmall = R"(
roles:
  drone:
    publish:
      - {topic: dg/agent/trajectory, partition: own}
    subscribe:
      - {topic: dg/agent/trajectory, partition: any}
      - {topic: dg/swarm/event}
  recorder:
    subscribe:
      - {topic: dg/swarm/event}
)";

TEST(Policy, DronePermissions) {
  const Policy p = Policy::parse(kSmall, "small.yaml");
  const std::string expected = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="drone-3">
      <subject_name>CN=drone-3, O=deformguide</subject_name>
      <validity>
        <not_before>2026-01-01T00:00:00</not_before>
        <not_after>2027-01-01T00:00:00</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics><topic>dg/agent/trajectory</topic></topics>
          <partitions><partition>agent/3</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>dg/agent/trajectory</topic></topics>
          <partitions><partition>*</partition></partitions>
        </subscribe>
        <subscribe>
          <topics><topic>dg/swarm/event</topic></topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  const std::time_t new_year = 1767225600;  // 2026-01-01T00:00:00Z
  EXPECT_EQ(permissions_xml(p, "drone", {3}, validity(new_year, 365)), expected);
}

TEST(Policy, Names) {
  const Policy p = Policy::parse(kSmall, "small.yaml");
  EXPECT_EQ(participant_name(p, "drone", {4095}), "drone-4095");
  EXPECT_EQ(participant_name(p, "drone", {5, 6, 7}), "drone-5-7");
  EXPECT_EQ(participant_name(p, "recorder", {}), "recorder");
  EXPECT_THROW(participant_name(p, "drone", {}), std::invalid_argument);
  EXPECT_THROW(participant_name(p, "drone", {4096}), std::invalid_argument);
  EXPECT_THROW(participant_name(p, "drone", {5, 7}), std::invalid_argument);
  EXPECT_THROW(participant_name(p, "drone", {-1}), std::invalid_argument);
  EXPECT_THROW(participant_name(p, "recorder", {1}), std::invalid_argument);
  EXPECT_THROW(participant_name(p, "pilot", {}), std::invalid_argument);
  EXPECT_EQ(certificate_subject("drone-3"), "/O=deformguide/CN=drone-3");
}

// A host of drones 5..7 may write its trajectory in each of their partitions and no other.
TEST(Policy, AHostOfDronesOwnsEachOfTheirPartitions) {
  const Policy p = Policy::parse(kSmall, "small.yaml");
  const std::string x = permissions_xml(p, "drone", {5, 6, 7}, validity(0, 1));
  EXPECT_NE(x.find("<grant name=\"drone-5-7\">"), std::string::npos);
  EXPECT_NE(x.find("<partitions><partition>agent/5</partition><partition>agent/6</partition>"
                   "<partition>agent/7</partition></partitions>"),
            std::string::npos);
  EXPECT_EQ(x.find("agent/4"), std::string::npos);
  EXPECT_EQ(x.find("agent/8"), std::string::npos);
}

TEST(Policy, GovernanceProtectsEverything) {
  const std::string g = governance_xml();
  for (const char* line :
       {"<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
        "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
        "<rtps_protection_kind>SIGN</rtps_protection_kind>", "<data_protection_kind>ENCRYPT</data_protection_kind>"})
    EXPECT_NE(g.find(line), std::string::npos) << line;
}

std::string error_of(const std::string& text) {
  try {
    Policy::parse(text, "bad.yaml");
  } catch (const util::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Policy, BadFilesNameKeyAndReason) {
  EXPECT_EQ(error_of("roles: {drone: {publish: [{topic: dg/a, partition: mine}]}}"),
            "bad.yaml: roles.drone.publish[0].partition: expected own or any, got 'mine'");
  EXPECT_EQ(error_of("roles: {drone: {publish: [{topic: 'dg/*'}]}}"),
            "bad.yaml: roles.drone.publish[0].topic: 'dg/*' is not a topic name (dg/..., letters, digits, / and _)");
  EXPECT_EQ(error_of("roles: {drone: {}}"), "bad.yaml: roles.drone: a role must publish or subscribe something");
  EXPECT_EQ(error_of("roles: {Drone-1: {subscribe: [{topic: dg/a}]}}"),
            "bad.yaml: roles.Drone-1: a role's name is lowercase letters and _");
  EXPECT_NE(error_of("roles: {drone: {publsh: []}}").find("publsh"), std::string::npos);
  EXPECT_NE(error_of("rules: {}").find("rules"), std::string::npos);
  EXPECT_NE(error_of("roles: [").find("bad.yaml: line"), std::string::npos);
  EXPECT_THROW(Policy::load("/nonexistent/policy.yaml"), util::ConfigError);
}

// The shipped policy names only topics of the table, per-drone ones with a partition and the
// others without, and every role's grants the services need (docs/security.md lists them).
TEST(Policy, ShippedPolicyMatchesTheTopicTable) {
  const Policy p = Policy::load(DG_POLICY);
  for (const char* role : {"drone", "ground", "operator", "recorder", "sim", "latency"}) EXPECT_NO_THROW(p.role(role));
  EXPECT_TRUE(p.role("drone").needs_id());
  for (const auto& [name, role] : p.roles)
    for (const auto* list : {&role.publish, &role.subscribe})
      for (const Grant& g : *list) {
        const dds::TopicInfo* t = nullptr;
        for (const auto& i : dds::topics())
          if (g.topic == i.name) t = &i;
        ASSERT_NE(t, nullptr) << name << ": " << g.topic;
        EXPECT_EQ(t->per_drone, g.partition != Grant::Partition::None) << name << ": " << g.topic;
      }
}

}  // namespace
}  // namespace dg::security
