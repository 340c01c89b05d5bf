#include "paas/paas_node.hpp"

#include <spdlog/spdlog.h>

#include <deque>
#include <map>
#include <mutex>
#include <variant>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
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
  std::map<int, traj::Trajectory> trajectories;  // agent id -> latest
  std::optional<traj::Trajectory> dvs;
};

}  // namespace

int run(const Options& options) {
  std::optional<formation::Paas> paas;
  if (!options.shape.empty()) paas.emplace(formation::load_shape(options.shape, options.d_z), options.params);

  dds::Participant node(dds::NodeOptions("dg-paas", msg::SENDER_PAAS));
  Inbox inbox;
  auto out = node.writer<msg::FormationAssignment>(dds::Topic::FormationAssignment);
  auto events = node.reader<msg::SwarmEvent>(dds::Topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.inputs.emplace_back(msgs::from_msg(m));
  });
  auto shapes = node.reader<msg::FormationShape>(dds::Topic::FormationShape, [&](const msg::FormationShape& m) {
    try {
      auto shape = msgs::from_msg(m);
      std::lock_guard<std::mutex> lock(inbox.mutex);
      inbox.inputs.emplace_back(ShapeInput{std::move(shape), m.width()});
    } catch (const formation::FormationError& e) {
      spdlog::warn("ignored shape '{}' from sender {}: {}", m.name().to_string(), m.header().sender(), e.what());
    }
  });
  auto trajectories = node.reader<msg::AgentTrajectory>(dds::Topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.trajectories.insert_or_assign(m.agent(), msgs::from_msg(m));
  });
  auto dvs = node.reader<msg::DvsTrajectory>(dds::Topic::Dvs, [&](const msg::DvsTrajectory& m) {
    std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.dvs = msgs::from_msg(m);
  });
  spdlog::info("running on domain {} ({}), shape {}", node.domain(), node.profile(),
               paas ? paas->shape().name() : std::string("from dg/formation/shape"));

  while (util::sleep_while_running(std::chrono::milliseconds(20))) {
    std::deque<Input> inputs;
    std::map<int, Eigen::Vector3d> positions;
    std::optional<formation::DvsState> dvs_state;  // none yet: PAAS centres the slots on the swarm
    {
      std::lock_guard<std::mutex> lock(inbox.mutex);
      inputs.swap(inbox.inputs);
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
