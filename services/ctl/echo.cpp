#include "ctl/echo.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "MissionGoal.h"
#include "OccupancyMap.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/json.hpp"
#include "util/process.hpp"

namespace dg::ctl {

namespace {

template <class M>
int echo_typed(dds::Topic topic, int count, double timeout_s) {
  dds::Participant node({"dg-ctl-echo", msg::SENDER_CTL});
  std::mutex out_mutex;
  std::atomic<int> printed{0};
  auto reader = node.reader<M>(topic, [&](const M& m) {
    std::lock_guard<std::mutex> lock(out_mutex);
    if (count > 0 && printed >= count) return;
    std::cout << msgs::to_json(m).dump() << '\n' << std::flush;
    ++printed;
  });
  const auto start = std::chrono::steady_clock::now();
  while (util::running() && (count == 0 || printed < count)) {
    if (timeout_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(timeout_s)) break;
    util::sleep_while_running(std::chrono::milliseconds(10));
  }
  if (reader->dropped() > 0) spdlog::warn("{} invalid samples dropped", reader->dropped());
  return (count > 0 && printed < count) ? 1 : 0;
}

}  // namespace

int echo(const std::string& name, int count, double timeout_s) {
  const auto topic = dds::find_topic(name);
  if (!topic) {
    std::string known;
    for (const auto& t : dds::topics()) known += std::string("\n  ") + t.name;
    spdlog::error("unknown topic '{}'; topics are:{}", name, known);
    return 2;
  }
  switch (*topic) {
    case dds::Topic::Odometry: return echo_typed<msg::Odometry>(*topic, count, timeout_s);
    case dds::Topic::Scan:
    case dds::Topic::SwarmCloud:
    case dds::Topic::LatencyPing:
    case dds::Topic::LatencyPong: return echo_typed<msg::PointCloud>(*topic, count, timeout_s);
    case dds::Topic::AgentTrajectory: return echo_typed<msg::AgentTrajectory>(*topic, count, timeout_s);
    case dds::Topic::OccupancyMap: return echo_typed<msg::OccupancyMap>(*topic, count, timeout_s);
    case dds::Topic::SwarmEvent: return echo_typed<msg::SwarmEvent>(*topic, count, timeout_s);
    case dds::Topic::FormationShape: return echo_typed<msg::FormationShape>(*topic, count, timeout_s);
    case dds::Topic::FormationAssignment: return echo_typed<msg::FormationAssignment>(*topic, count, timeout_s);
    case dds::Topic::Dvs: return echo_typed<msg::DvsTrajectory>(*topic, count, timeout_s);
    case dds::Topic::MissionGoal: return echo_typed<msg::MissionGoal>(*topic, count, timeout_s);
  }
  return 2;
}

}  // namespace dg::ctl
