#include "paas/paas_node.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <optional>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
#include "formation/paas_host.hpp"
#include "util/clock.hpp"
#include "util/inbox.hpp"
#include "util/latest_worker.hpp"
#include "util/process.hpp"

namespace dg::paas {

int run(const Options& options) {
  std::optional<formation::Shape> shape;
  if (!options.shape.empty()) shape = formation::load_shape(options.shape, options.d_z);
  formation::PaasHost host(std::move(shape), options.params, options.liveness);
  util::Inbox<formation::PaasHost> in;

  dds::Participant node(dds::NodeOptions("dg-paas", msg::SENDER_PAAS));
  const auto now = [&] { return node.clock().now_ns(); };
  auto out = node.writer(dds::topic::FormationAssignment);
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    in.push([e = msgs::from_msg(m)](formation::PaasHost& h) { h.on_event(e); });
  });
  // A shape's validation costs up to 0.6 s at the limits (docs/benchmarks.md): not on the listener
  // thread, which also delivers the plans liveness is judged on, nor on the loop.
  util::LatestWorker<msg::FormationShape> shape_checker([&](msg::FormationShape& m) {
    try {
      in.push([s = msgs::from_msg(m), width = m.width()](formation::PaasHost& h) mutable {
        h.on_shape(std::move(s), width);
      });
    } catch (const formation::FormationError& e) {
      spdlog::warn("ignored shape '{}' from sender {}: {}", m.name().to_string(), m.header().sender(), e.what());
    }
  });
  auto shapes = node.reader(dds::topic::FormationShape, [&](const msg::FormationShape& m) { shape_checker.post(m); });
  auto trajectories = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    in.push([id = static_cast<int>(m.agent()), t = msgs::from_msg(m)](formation::PaasHost& h) mutable {
      h.on_trajectory(id, std::move(t));
    });
  });
  // A drone whose planner died leaves the formation, so the others close its slot instead of flying
  // around a hole. The LEAVE goes out on the event topic and is applied when it comes back, like
  // any other, so dg-record and the log see it.
  auto events_out = node.writer(dds::topic::SwarmEvent);
  trajectories->on_instance_lost([&](int agent) { in.push([agent](formation::PaasHost& h) { h.on_lost(agent); }); });
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    in.push([t = msgs::from_msg(m)](formation::PaasHost& h) mutable { h.on_dvs(std::move(t)); });
  });
  spdlog::info("running on domain {} ({}), shape {}", node.domain(), node.profile(),
               host.paas() ? host.paas()->shape().name() : std::string("from dg/formation/shape"));

  while (util::sleep_while_running(std::chrono::milliseconds(20))) {
    in.drain(host);
    for (const formation::SwarmEvent& e : host.liveness(now())) {
      const int agent = e.agents.front();
      if (e.kind == formation::SwarmEvent::Kind::Leave)
        spdlog::warn("agent {}: its planner is gone ({}): announcing its LEAVE", fmt::join(e.agents, ", "), e.reason);
      else
        spdlog::warn("agent {}: its planner is back: announcing its JOIN", agent);
      msg::SwarmEvent m;
      msgs::to_msg(e, m);
      m.event_id(util::unique_event_id(static_cast<std::uint64_t>(agent)));
      events_out->write(m);
    }
    if (const formation::Assignment* a = host.step(now())) {
      msg::FormationAssignment m;
      msgs::to_msg(*a, m);
      out->write(m);
    }
  }
  spdlog::info("events: {} accepted, {} invalid dropped, {} refused by PAAS", events->accepted(), events->dropped(),
               host.paas() ? host.paas()->refused() : 0);
  return 0;
}

}  // namespace dg::paas
