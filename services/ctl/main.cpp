// dg-ctl: the command line for people and scripts — join, leave, goal, shape, start, echo (design.md §2).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "limits/limits.hpp"
#include "FormationShape.h"
#include "MissionGoal.h"
#include "SwarmEvent.h"
#include "ctl/echo.hpp"
#include "dds/node.hpp"
#include "formation/shape.hpp"
#include "msgs/convert.hpp"
#include "scenario/scenario.hpp"
#include "util/clock.hpp"
#include "util/process.hpp"

using namespace dg;

namespace {

// Publishes one sample and returns only when the readers present have acknowledged it: dg-ctl
// exits right after, and a transient-local sample dies with its writer.
template <class M, dds::Topic T>
int deliver(dds::TopicTag<M, T> topic, M& sample, double wait_s) {
  dds::Participant node({"dg-ctl", msg::SENDER_CTL});
  auto writer = node.writer(topic);
  const auto wait = std::chrono::milliseconds(static_cast<long>(1000 * wait_s));
  if (!writer->wait_for_readers(1, wait)) {
    spdlog::error(
        "no reader of {} appeared within {} s: nothing sent (is the mission running, same domain "
        "and profile?)",
        dds::info(topic).name, wait_s);
    return util::kExitUnheard;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the other readers match too
  const int readers = writer->matched_readers();
  if (!writer->write(sample) || !writer->wait_for_acks(wait)) {
    spdlog::error("{}: not acknowledged within {} s", dds::info(topic).name, wait_s);
    return util::kExitUnheard;
  }
  spdlog::info("{}: delivered to {} reader(s)", dds::info(topic).name, readers);
  return 0;
}

unsigned long long new_event_id() { return util::unique_event_id(static_cast<std::uint64_t>(getpid())); }

// Plays a scenario: its formation shape, the JOIN of the initial agents at their start positions,
// the goal, then every event at its mission time. The writers stay up until the time limit (or a
// signal) so that a service started late still gets every event (transient local).
int play(const std::string& file, double wait_s) {
  const auto sc = scenario::load_scenario(file);
  dds::Participant node({"dg-ctl", msg::SENDER_CTL});
  auto shapes = node.writer(dds::topic::FormationShape);
  auto events = node.writer(dds::topic::SwarmEvent);
  auto goals = node.writer(dds::topic::MissionGoal);
  const auto wait = std::chrono::milliseconds(static_cast<long>(1000 * wait_s));
  if (!events->wait_for_readers(1, wait) || !shapes->wait_for_readers(1, wait)) {
    spdlog::error("no reader of dg/swarm/event and dg/formation/shape within {} s (is dg-paas running?)", wait_s);
    return util::kExitUnheard;
  }
  // The shape first, acknowledged, so that the start JOIN finds it (dg-paas would hold the JOIN
  // until a shape came).
  msg::FormationShape shape;
  msgs::to_msg(sc.shape, shape);
  shape.width(sc.width);
  if (!shapes->write(shape) || !shapes->wait_for_acks(wait)) {
    spdlog::error("dg/formation/shape not acknowledged within {} s", wait_s);
    return util::kExitUnheard;
  }
  const unsigned long long base = new_event_id() & ~0xFFFFull;  // ids unique to this run
  formation::SwarmEvent start{base, formation::SwarmEvent::Kind::Join, {}, sc.start, scenario::kReasonScenarioStart};
  for (int i = 0; i < sc.agents.count; ++i) start.agents.push_back(i);
  msg::SwarmEvent m;
  msgs::to_msg(start, m);
  events->write(m);
  msg::MissionGoal goal;
  goal.position(msgs::to_vec3(sc.goal));
  goal.v_max(sc.agents.v_max);
  goal.a_max(sc.agents.a_max);
  goals->write(goal);
  spdlog::info("{}: {} agents started, goal ({:.1f}, {:.1f}, {:.1f}), {} events to play", sc.name, sc.agents.count,
               sc.goal.x(), sc.goal.y(), sc.goal.z(), sc.events.size());
  const std::int64_t t0 = node.clock().now_ns();
  const auto at = [&](double t) { return t0 + static_cast<std::int64_t>(1e9 * t); };
  for (const auto& e : sc.events) {
    while (util::running() && node.clock().now_ns() < at(e.t)) util::sleep_while_running(std::chrono::milliseconds(10));
    if (!util::running()) return 0;
    formation::SwarmEvent ev = e.event;
    ev.id = base + e.event.id;
    msgs::to_msg(ev, m);
    events->write(m);
    spdlog::info("t = {:.2f} s: {} {} agent(s)", e.t, ev.kind == formation::SwarmEvent::Kind::Join ? "join" : "leave",
                 ev.agents.size());
  }
  while (util::running() && node.clock().now_ns() < at(sc.time_limit))
    util::sleep_while_running(std::chrono::milliseconds(50));
  return 0;
}

msg::Vec3 vec3(const std::vector<double>& v) {
  msg::Vec3 out;
  out.x(v.at(0));
  out.y(v.at(1));
  out.z(v.at(2));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dg-ctl: send join/leave events and the mission goal, or echo any topic as JSON lines.\n"
      "DDS domain and QoS profile come from DG_DOMAIN and DG_PROFILE (default 0, local)."};
  app.require_subcommand(1);
  util::ProcessOptions process;
  util::add_process_options(app, process);
  double wait_s = 5.0;
  app.add_option("--wait", wait_s, "seconds to wait for readers and acknowledgements")->capture_default_str();

  std::vector<int> ids;
  std::vector<std::vector<double>> at;
  std::string reason = "dg-ctl";
  auto* join = app.add_subcommand("join", "agents join the formation, hovering where they are");
  const auto id_range = CLI::Range(0, limits::kMaxAgentId);
  const auto coordinate_range = CLI::Range(-limits::kMaxCoordinate, limits::kMaxCoordinate);
  join->add_option("--id", ids, "agent id (repeat for several)")->required()->check(id_range);
  join->add_option("--at", at, "x,y,z position of each joining agent, m (one per --id)")
      ->required()
      ->delimiter(',')
      ->expected(1, limits::kMaxEventAgents)
      ->check(coordinate_range);
  join->add_option("--reason", reason, "why, for the log");

  auto* leave = app.add_subcommand("leave", "agents leave the formation");
  leave->add_option("--id", ids, "agent id (repeat for several)")->required()->check(id_range);
  leave->add_option("--reason", reason, "why, for the log");

  std::vector<double> goal_xyz;
  double v_max = 2.0, a_max = 7.0;
  auto* goal = app.add_subcommand("goal", "set the mission goal of the formation's centroid");
  goal->add_option("position", goal_xyz, "x,y,z, m")->required()->delimiter(',')->expected(3)->check(coordinate_range);
  goal->add_option("--v-max", v_max, "speed limit, m/s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(CLI::Range(0.0, limits::kMaxSpeed));
  goal->add_option("--a-max", a_max, "acceleration limit, m/s^2")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(CLI::Range(0.0, limits::kMaxAcceleration));

  std::string shape_file;
  double d_z = formation::kDefaultLayerSpacing;
  auto* shape = app.add_subcommand("shape", "set the desired formation shape (dg-paas repartitions)");
  shape->add_option("shape", shape_file, "built-in name or YAML shape file")->required();
  shape->add_option("--d-z", d_z, "layer spacing for sliced solids, m")->capture_default_str();
  double width = 0.0;
  shape->add_option("--width", width, "desired y-extent of the formation, m (0: the smallest safe scale)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, limits::kMaxWidth));

  std::string scenario_file;
  auto* start = app.add_subcommand("start", "play a scenario: start JOIN, goal, then its events on time");
  start->add_option("scenario", scenario_file, "scenario YAML")->required();

  std::string topic;
  int count = 0;
  double timeout_s = 0;
  auto* echo = app.add_subcommand("echo", "print every sample of a topic as one JSON line");
  echo->add_option("topic", topic, "topic name, e.g. dg/swarm/event")->required();
  echo->add_option("--count", count, "exit after this many samples (exit 1 if not reached)");
  echo->add_option("--timeout", timeout_s, "exit after this many seconds");

  auto* list = app.add_subcommand("topics", "list the topics with their types and QoS");

  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  try {
    util::init_process("dg-ctl", process);
    if (*list) {
      for (const auto& t : dds::topics()) std::printf("%-26s %-31s %s\n", t.name, t.type, t.qos);
      return 0;
    }
    if (*echo) return ctl::echo(topic, count, timeout_s);
    if (*start) return play(scenario_file, wait_s);
    if (*join || *leave) {
      msg::SwarmEvent e;
      e.event_id(new_event_id());
      e.kind(*join ? msg::JOIN : msg::LEAVE);
      e.agents(ids);
      if (*join) {
        if (at.size() != ids.size()) {
          spdlog::error("join: {} --id but {} --at; give one position per agent", ids.size(), at.size());
          return 2;
        }
        for (const auto& p : at) {
          if (p.size() != 3) {
            spdlog::error("join: --at takes x,y,z");
            return 2;
          }
          e.positions().push_back(vec3(p));
        }
      }
      e.reason(reason);
      return deliver(dds::topic::SwarmEvent, e, wait_s);
    }
    if (*shape) {
      msg::FormationShape m;
      msgs::to_msg(formation::load_shape(shape_file, d_z), m);
      m.width(width);
      return deliver(dds::topic::FormationShape, m, wait_s);
    }
    if (*goal) {
      msg::MissionGoal g;
      g.position(vec3(goal_xyz));
      g.v_max(v_max);
      g.a_max(a_max);
      return deliver(dds::topic::MissionGoal, g, wait_s);
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 2;
}
