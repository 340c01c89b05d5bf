#include "paas/paas_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <deque>
#include <map>
#include <mutex>
#include <variant>
#include <vector>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
#include "util/clock.hpp"
#include "util/process.hpp"

namespace dg::paas {

namespace {

// What the DDS threads hand to the main loop, in arrival order: events must be applied in order.
struct ShapeInput {
  formation::Shape shape;
  double width;  // FormationShape.width
};
using Input = std::variant<formation::SwarmEvent, ShapeInput>;

struct Inbox {
  std::mutex mutex;
  std::deque<Input> inputs;
  std::vector<int> silent;  // agents whose planner is gone, to be announced as leaving
  std::map<int, traj::Trajectory> trajectories;  // agent id -> latest
  std::map<int, std::int64_t> heard_ns;          // agent id -> when its latest trajectory came
  std::optional<traj::Trajectory> dvs;
};

}  // namespace

int run(const Options& options) {
  std::optional<formation::Paas> paas;
  if (!options.shape.empty()) paas.emplace(formation::load_shape(options.shape, options.d_z), options.params);

  dds::Participant node(dds::NodeOptions("dg-paas", msg::SENDER_PAAS));
  Inbox inbox;
  auto out = node.writer(dds::topic::FormationAssignment);
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.inputs.emplace_back(msgs::from_msg(m));
  });
  auto shapes = node.reader(dds::topic::FormationShape, [&](const msg::FormationShape& m) {
    try {
      auto shape = msgs::from_msg(m);
      std::lock_guard<std::mutex> lock(inbox.mutex);
      inbox.inputs.emplace_back(ShapeInput{std::move(shape), m.width()});
    } catch (const formation::FormationError& e) {
      spdlog::warn("ignored shape '{}' from sender {}: {}", m.name().to_string(), m.header().sender(), e.what());
    }
  });
  auto trajectories = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.trajectories.insert_or_assign(m.agent(), msgs::from_msg(m));
    inbox.heard_ns[m.agent()] = node.clock().now_ns();
  });
  // A drone whose planner died leaves the formation, so the others close its slot instead of flying
  // around a hole: when its writer's liveliness lapses (1 s lease), or when nothing came from it for
  // silent_s. [decision] Both: under dg-launch a killed host's writers were reported only when its
  // participant's lease ended (3 s on `local`), not at their 1 s liveliness lease (Fast DDS 2.9
  // keeps one liveliness state per participant for several readers and writers: eProsima/Fast-DDS
  // #4373, #4610, fixed in later releases). The price: a host starved of CPU (or stalled by a
  // killed neighbour's shared memory) for silent_s of mission time is taken as gone. The LEAVE goes
  // out on the event topic, and is applied when it comes back, like any other, so dg-record and the
  // log see it.
  auto leaves = node.writer(dds::topic::SwarmEvent);
  trajectories->on_instance_lost([&](int agent) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.silent.push_back(agent);
    inbox.trajectories.erase(agent);
    inbox.heard_ns.erase(agent);
  });
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.dvs = msgs::from_msg(m);
  });
  spdlog::info("running on domain {} ({}), shape {}", node.domain(), node.profile(),
               paas ? paas->shape().name() : std::string("from dg/formation/shape"));

  while (util::sleep_while_running(std::chrono::milliseconds(20))) {
    std::deque<Input> inputs;
    std::map<int, Eigen::Vector3d> positions;
    std::optional<formation::DvsState> dvs_state;  // none yet: PAAS centres the slots on the swarm
    std::vector<int> silent;
    {
      std::lock_guard<std::mutex> lock(inbox.mutex);
      inputs.swap(inbox.inputs);
      silent.swap(inbox.silent);
      const std::int64_t now = node.clock().now_ns();
      for (auto it = inbox.heard_ns.begin(); it != inbox.heard_ns.end();) {
        if (now - it->second <= static_cast<std::int64_t>(1e9 * options.silent_s)) {
          ++it;
          continue;
        }
        silent.push_back(it->first);
        inbox.trajectories.erase(it->first);
        it = inbox.heard_ns.erase(it);
      }
    }
    for (int agent : silent) {
      const std::vector<int> current = paas ? paas->agents() : std::vector<int>{};
      if (!std::binary_search(current.begin(), current.end(), agent)) continue;  // gone already
      spdlog::warn("agent {}: its planner is gone (liveliness lost, or silent for {} s): announcing its LEAVE", agent,
                   options.silent_s);
      msg::SwarmEvent e;
      e.event_id(util::unique_event_id(static_cast<std::uint64_t>(agent)));
      e.kind(msg::LEAVE);
      e.agents().push_back(agent);
      e.reason(msgs::kReasonPlannerLost);
      leaves->write(e);
    }
    {
      std::lock_guard<std::mutex> lock(inbox.mutex);
      if (inputs.empty()) continue;
      const std::int64_t now = node.clock().now_ns();
      for (const auto& [id, t] : inbox.trajectories) positions[id] = t.position(t.local_time(now));
      if (inbox.dvs) {
        const Eigen::VectorXd s = inbox.dvs->position(inbox.dvs->local_time(now));
        dvs_state = formation::DvsState{s.head<3>(), std::nullopt, s(4)};
      }
    }
    bool changed = false;
    for (auto& input : inputs) {
      if (auto* in = std::get_if<ShapeInput>(&input)) {
        spdlog::info("shape is now '{}' ({} layers, width {} m)", in->shape.name(), in->shape.layers().size(), in->width);
        if (!paas) paas.emplace(in->shape, options.params);
        paas->set_shape(std::move(in->shape), in->width);
        changed = true;
      } else if (paas) {
        changed = paas->apply(std::get<formation::SwarmEvent>(input)) || changed;
      } else {
        spdlog::warn("event {} before any shape: ignored (start dg-paas with --shape)",
                     std::get<formation::SwarmEvent>(input).id);
      }
    }
    if (!changed || !paas || paas->agents().empty()) continue;
    try {
      const auto& a = paas->recompute(positions, dvs_state);
      msg::FormationAssignment m;
      msgs::to_msg(a, m);
      out->write(m);
    } catch (const formation::FormationError& e) {
      spdlog::error("no new assignment, the last one stays: {}", e.what());
    }
  }
  spdlog::info("events: {} applied, {} invalid dropped", events->accepted(), events->dropped());
  return 0;
}

}  // namespace dg::paas
