#include "guidance/guidance_node.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "MissionGoal.h"
#include "OccupancyMap.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "util/file.hpp"
#include "util/latest_worker.hpp"
#include "util/peer_watch.hpp"
#include "util/process.hpp"

namespace dg::guidance_node {

namespace {

// Everything the DDS threads deliver; the planning loop copies what it needs under the lock.
struct Inbox {
  std::mutex mutex;
  std::optional<formation::Assignment> assignment;
  std::optional<msg::MissionGoal> goal;
  std::shared_ptr<const map::OccupancyMap> map;
  std::map<int, traj::Trajectory> trajectories;  // agent id -> latest
  std::map<int, Eigen::Vector3d> joined_at;      // agent id -> JOIN position (before it has a plan)
  std::optional<traj::Trajectory> resumed;       // a DVS of an earlier dg-guidance (transient local)
};

}  // namespace

int run(const Options& options) {
  guidance::Guidance planner(options.params);
  dds::Participant node(dds::NodeOptions("dg-guidance", msg::SENDER_GUIDANCE));
  Inbox in;
  auto out = node.writer(dds::topic::Dvs);
  auto assignments = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    in.assignment = msgs::from_msg(m);
  });
  auto goals = node.reader(dds::topic::MissionGoal, [&](const msg::MissionGoal& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    in.goal = m;
  });
  // Decoding a map takes milliseconds: not on the listener thread, which also delivers the plans.
  util::LatestWorker<msg::OccupancyMap> map_decoder([&](msg::OccupancyMap& m) {
    try {
      auto decoded = std::make_shared<const map::OccupancyMap>(msgs::from_msg(m));
      std::lock_guard<std::mutex> lock(in.mutex);
      in.map = std::move(decoded);
    } catch (const map::MapDecodeError& e) {
      spdlog::warn("map from sender {} not decoded, keeping the last one: {}", m.header().sender(), e.what());
    }
  });
  auto maps = node.reader(dds::topic::OccupancyMap, [&](const msg::OccupancyMap& m) { map_decoder.post(m); });
  auto trajectories = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    in.trajectories.insert_or_assign(m.agent(), msgs::from_msg(m));
  });
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    for (std::size_t i = 0; i < m.positions().size(); ++i)
      in.joined_at[m.agents()[i]] = msgs::from_vec3(m.positions()[i]);
  });
  // A DVS of another dg-guidance still running (a standby) arrives here (transient local) and the
  // new plan continues from it. A crashed instance's DVS dies with its writer: then the plan starts
  // from the formation the agents are flying (plan_start), not from rest.
  auto previous = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    if (m.header().sender() == msg::SENDER_GUIDANCE && !in.resumed) in.resumed = msgs::from_msg(m);
  });
  spdlog::info("planning at {} Hz on domain {} ({})", options.rate_hz, node.domain(), node.profile());

  std::optional<traj::Trajectory> last;
  int waited = 0;  // planning periods without an assignment or a goal
  // dg-paas's assignment once the agents plan, and the operator's goal once dg-paas has assigned
  // (so an operator has started the mission): a peer never heard and not even matched is a pairing
  // that never completed. Waiting for an operator who gave drones and a shape but no goal yet
  // restarts it every few seconds, which costs nothing: a new one hears the goal as well.
  util::PeerWatch paas(options.unheard_restart_s), operator_goal(options.unheard_restart_s);
  int code = 0;
  // The rate is per mission second: at time scale k < 1 the loop waits 1/k times longer in wall time.
  const std::chrono::nanoseconds period(node.clock().to_wall_ns(static_cast<std::int64_t>(1e9 / options.rate_hz)));
  while (util::sleep_while_running(period)) {
    const std::int64_t start_ns = node.clock().now_ns() + static_cast<std::int64_t>(1e9 * options.lead_s);
    guidance::GuidanceInput input;
    std::optional<formation::Assignment> assignment;
    std::shared_ptr<const map::OccupancyMap> map;
    std::map<int, Eigen::Vector3d> positions, velocities;
    {
      std::lock_guard<std::mutex> lock(in.mutex);
      const std::int64_t now_ns = node.clock().now_ns();
      const bool planning = trajectories->accepted() > 0;
      paas.update(now_ns, planning, static_cast<int>(assignments->matched_writers()), in.assignment.has_value());
      operator_goal.update(now_ns, planning && in.assignment, static_cast<int>(goals->matched_writers()),
                           in.goal.has_value());
      if (paas.cut_off(now_ns) || operator_goal.cut_off(now_ns)) {
        spdlog::error(
            "no {} and no writer of it matched for {} s while the agents' plans arrive; exiting to be "
            "started again",
            paas.cut_off(now_ns) ? "assignment" : "goal", options.unheard_restart_s);
        code = util::kExitUnheard;
        break;
      }
      if (!in.assignment || !in.goal) {
        // Every few seconds, with what has arrived: a reader that hears nothing at all while
        // writers are matched tells a deaf transport from a silent publisher.
        if (waited++ % (5 * static_cast<int>(options.rate_hz) + 1) == 0)
          spdlog::info(
              "waiting for an assignment ({} writers matched) and a goal ({}); heard so far: {} trajectories, {} maps",
              assignments->matched_writers(), goals->matched_writers(), trajectories->accepted(), maps->accepted());
        continue;
      }
      assignment = in.assignment;
      map = in.map;
      input.goal = msgs::from_vec3(in.goal->position());
      input.v_max = in.goal->v_max();
      input.a_max = in.goal->a_max();
      if (!last && in.resumed) last = in.resumed;
      positions = in.joined_at;
      for (const auto& [id, t] : in.trajectories) {
        positions[id] = t.position(t.local_time(start_ns));
        velocities[id] = t.velocity(t.local_time(start_ns));
      }
    }
    const auto head = guidance::plan_start(last ? &*last : nullptr, *assignment, positions, start_ns, velocities);
    if (!head) continue;  // no agent of the assignment has a known position yet
    input.state = *head;
    input.start_ns = start_ns;
    input.assignment = &*assignment;
    std::optional<guidance::MapEnvironment> env;
    if (map) env.emplace(*map);
    input.env = env ? &*env : nullptr;  // no map yet: free space
    input.positions = &positions;

    const auto plan = planner.plan(input);
    if (plan.status != guidance::PlanStatus::Ok) spdlog::warn("holding: {}", plan.reason);
    if (plan.trajectory.empty()) continue;
    msg::DvsTrajectory m;
    msgs::to_msg(plan.trajectory, plan.assignment_seq, m);
    out->write(m);
    last = plan.trajectory;
  }
  spdlog::info("dropped invalid samples: assignments {}, goals {}, maps {}, trajectories {}, events {}",
               assignments->dropped(), goals->dropped(), maps->dropped(), trajectories->dropped(), events->dropped());
  if (!options.delivery_out.empty() &&
      !util::write_file(options.delivery_out, dds::to_json(trajectories->delivery()).dump(2) + "\n"))
    return 1;
  return code;
}

}  // namespace dg::guidance_node
