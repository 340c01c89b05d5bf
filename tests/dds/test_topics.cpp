// The topic table's two halves: at compile time a topic's tag carries its message type, so writing
// or reading a topic as another type does not compile; at run time the table dg-ctl looks names up
// in is the same list.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "AgentTrajectory.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "dds/node.hpp"

namespace dg::dds {
namespace {

// Detection idiom: true when `participant.writer<M>(tag)` is well-formed.
template <class M, class Tag, class = void>
struct CanWriteAs : std::false_type {};
template <class M, class Tag>
struct CanWriteAs<M, Tag, std::void_t<decltype(std::declval<Participant&>().writer<M>(std::declval<Tag>()))>>
    : std::true_type {};

// True when `participant.reader(tag, callback)` is well-formed.
template <class Tag, class Callback, class = void>
struct CanRead : std::false_type {};
template <class Tag, class Callback>
struct CanRead<
    Tag, Callback,
    std::void_t<decltype(std::declval<Participant&>().reader(std::declval<Tag>(), std::declval<Callback>()))>>
    : std::true_type {};

using Trajectories = decltype(topic::AgentTrajectory);
using Odometry = decltype(topic::Odometry);
using Scans = decltype(topic::Scan);
const auto on_odometry = [](const msg::Odometry&) {};
const auto on_cloud = [](const msg::PointCloud&) {};

static_assert(CanWriteAs<msg::AgentTrajectory, Trajectories>::value);
static_assert(!CanWriteAs<msg::Odometry, Trajectories>::value,
              "a trajectory topic written as odometry must not compile");
static_assert(CanWriteAs<msg::PointCloud, Scans>::value);
static_assert(!CanWriteAs<msg::PointCloud, Odometry>::value);
static_assert(CanRead<Odometry, decltype(on_odometry)>::value);
static_assert(!CanRead<Odometry, decltype(on_cloud)>::value, "odometry read as a cloud must not compile");
static_assert(!CanRead<Scans, std::function<void(const msg::Odometry&)>>::value);
// The writer a topic gives is of its type only: it cannot be kept where another type's writer goes.
static_assert(std::is_same_v<decltype(std::declval<Participant&>().writer(topic::Scan)),
                             std::unique_ptr<Writer<msg::PointCloud>>>);
static_assert(!std::is_convertible_v<decltype(std::declval<Participant&>().writer(topic::Scan)),
                                     std::unique_ptr<Writer<msg::Odometry>>>);

TEST(Topics, EveryTagIsTheTablesRowInTheTablesOrder) {
  std::vector<Topic> visited;
  for_each_topic([&](auto tag) {
    ASSERT_LT(visited.size(), topics().size());
    EXPECT_EQ(&info(tag), &topics()[visited.size()]);
    visited.push_back(decltype(tag)::id);
  });
  ASSERT_EQ(visited.size(), topics().size());
  for (std::size_t i = 0; i < visited.size(); ++i) EXPECT_EQ(topics()[i].topic, visited[i]) << topics()[i].name;
}

TEST(Topics, NamesAreUniqueSoDgCtlFindsEachByName) {
  std::set<std::string> names;
  for (const TopicInfo& t : topics()) EXPECT_TRUE(names.insert(t.name).second) << t.name;
}

TEST(Topics, TheRowsSayTheTagsTypesAndWhichTopicsArePerDrone) {
  EXPECT_STREQ(info(topic::Scan).type, "dg::msg::PointCloud");
  EXPECT_STREQ(info(topic::Dvs).type, "dg::msg::DvsTrajectory");
  EXPECT_STREQ(info(topic::Dvs).name, "dg/guidance/dvs");
  std::set<std::string> per_drone;
  for (const TopicInfo& t : topics())
    if (t.per_drone) per_drone.insert(t.name);
  EXPECT_EQ(per_drone,
            (std::set<std::string>{"dg/agent/odom", "dg/agent/scan", "dg/sim/truth", "dg/agent/trajectory"}));
}

}  // namespace
}  // namespace dg::dds
