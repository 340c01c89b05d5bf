#include "ctl/echo.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <optional>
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

template <class Tag>
int echo_typed(Tag topic, int count, double timeout_s) {
  using M = typename Tag::Message;
  dds::Participant node({"dg-ctl-echo", msg::SENDER_CTL});
  std::mutex out_mutex;
  std::atomic<int> printed{0};
  auto reader = node.reader(topic, [&](const M& m) {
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
  std::optional<int> code;
  dds::for_each_topic([&](auto topic) {
    if (name == dds::info(topic).name) code = echo_typed(topic, count, timeout_s);
  });
  if (code) return *code;
  std::string known;
  for (const auto& t : dds::topics()) known += std::string("\n  ") + t.name;
  spdlog::error("unknown topic '{}'; topics are:{}", name, known);
  return 2;
}

}  // namespace dg::ctl
