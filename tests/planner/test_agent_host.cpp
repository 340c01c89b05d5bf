#include <gtest/gtest.h>

#include <variant>

#include "planner/agent_host.hpp"
#include "planner/safety.hpp"
#include "planner/terms.hpp"
#include "support.hpp"
#include "util/inbox.hpp"

namespace {

using dg::formation::SwarmEvent;
using dg::planner::AgentHost;
using dg::planner::State;
using dg::planner::test::at;
using Eigen::Vector3d;

const dg::planner::HostParams kHost{5.0, 0.05, 1.0, 10.0, 10, 5.0, 8.0};

dg::traj::Trajectory moving(const Vector3d& p, const Vector3d& v, double t) {
  return dg::planner::brake_trajectory({p, v, Vector3d::Zero()}, 1.0, at(t));
}

Vector3d where(const dg::traj::Trajectory& plan, double t) { return plan.position(plan.local_time(at(t))); }

SwarmEvent leave(std::uint64_t id, int agent, std::string reason = "") {
  return {id, SwarmEvent::Kind::Leave, {agent}, {}, std::move(reason)};
}

std::vector<int> drain(AgentHost& host, double t) {
  std::vector<int> order;
  while (const auto id = host.next(at(t))) {
    order.push_back(*id);
    host.replan(*id, at(t));
  }
  return order;
}

AgentHost hovering(const std::vector<int>& ids) {
  AgentHost host(ids, dg::planner::test::agent_params(), kHost);
  for (int id : ids) host.on_odometry(id, {Vector3d(2.0 * id, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(0.0));
  return host;
}

TEST(AgentHost, ALeaverOnCommandIsNoObstacleButADroneTakenAsSilentStillIs) {
  AgentHost host({0}, dg::planner::test::agent_params(), kHost);
  host.on_trajectory(7, moving({5, 0, 1.5}, {1, 0, 0}, 0.0), at(0.0));
  host.on_event(leave(1, 7, dg::formation::kReasonPlannerLost), at(0.1));
  EXPECT_EQ(host.others().count(7), 1u);  // its host stalled; it may still fly
  host.on_event(leave(2, 7), at(0.3));
  EXPECT_EQ(host.others().count(7), 0u);
  host.on_trajectory(7, moving({5, 0, 1.5}, {1, 0, 0}, 0.3), at(0.35));  // in flight when its LEAVE came
  EXPECT_EQ(host.others().count(7), 0u);
}

// A silent drone's vehicle flies its last plan and then holds still at its end (an autopilot
// holds its last setpoint): the others must expect it there, not flying on at its final velocity.
TEST(AgentHost, ADroneTakenAsSilentIsExpectedStillAtItsLastPlansEnd) {
  AgentHost host({0}, dg::planner::test::agent_params(), kHost);
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(dg::traj::kCoeffs, 3);
  coeffs.row(0) = Vector3d(5, 0, 1.5).transpose();
  coeffs.row(1) = Vector3d(1, 0, 0).transpose();  // 1 m/s along x for 1 s, still moving at its end
  host.on_trajectory(7, dg::traj::Trajectory(at(0.0), Eigen::VectorXd::Constant(1, 1.0), coeffs), at(0.0));
  const auto past_end = [&] {
    const auto& plan = host.others().at(7);
    return dg::planner::motion(plan, plan.local_time(at(3.0))).p;
  };
  EXPECT_NEAR(past_end().x(), 8.0, 1e-9) << "a live drone's plan runs on at its final velocity";
  host.on_event(leave(1, 7, dg::formation::kReasonPlannerLost), at(1.5));
  EXPECT_TRUE(past_end().isApprox(Vector3d(6, 0, 1.5), 1e-12)) << past_end().transpose();
}

TEST(AgentHost, AJoinerNotYetHeardFromIsAtRestWhereItJoinedUntilItsFirstPlan) {
  AgentHost host({0}, dg::planner::test::agent_params(), kHost);
  host.on_event({1, SwarmEvent::Kind::Join, {9}, {Vector3d(3, 4, 1.5)}, ""}, at(1.0));
  ASSERT_EQ(host.others().count(9), 1u);
  EXPECT_TRUE(where(host.others().at(9), 5.0).isApprox(Vector3d(3, 4, 1.5)));
  host.on_trajectory(9, moving({3, 4, 1.5}, {1, 0, 0}, 1.2), at(1.2));
  EXPECT_GT(where(host.others().at(9), 1.3).x(), 3.05);
}

// A drone whose host stalls holds the end of its last plan: it is in the way however old that is.
TEST(AgentHost, AnotherDronesLastPlanCountsHoweverOldUntilItLeavesOnCommand) {
  AgentHost host({0}, dg::planner::test::agent_params(), kHost);
  host.on_trajectory(7, moving({5, 0, 1.5}, {1, 0, 0}, 0.0), at(0.0));
  host.on_event(leave(1, 7, dg::formation::kReasonPlannerLost), at(1.5));
  ASSERT_EQ(host.others().count(7), 1u);
  EXPECT_TRUE(where(host.others().at(7), 60.0).isApprox(where(host.others().at(7), 30.0)));  // hovering
  host.on_event(leave(2, 7), at(61.0));
  EXPECT_EQ(host.others().count(7), 0u);
}

TEST(AgentHost, EveryJoinedDroneOncePerCycleAndACrossedOneFirst) {
  AgentHost host = hovering({0, 1, 2});
  host.on_odometry(5, {}, at(0.0));  // not hosted: ignored
  host.start_cycle();
  EXPECT_EQ(drain(host, 0.0), (std::vector<int>{0, 1, 2}));
  // A plan from elsewhere that flies through drone 2's spot (4, 0, 1.5) makes it replan first.
  host.start_cycle();
  host.on_trajectory(7, moving({2.5, 0, 1.5}, {3, 0, 0}, 0.2), at(0.2));
  EXPECT_EQ(drain(host, 0.2), (std::vector<int>{2, 0, 1}));
}

TEST(AgentHost, ADroneWithoutOdometryOrThatLeftOrThatMissesTheCycleDoesNotReplan) {
  AgentHost host = hovering({0, 1});
  host.start_cycle({1});
  EXPECT_EQ(drain(host, 0.0), (std::vector<int>{0}));
  dg::planner::AgentHost fresh({0, 1, 3}, dg::planner::test::agent_params(), kHost);
  fresh.on_odometry(0, {}, at(0.0));
  fresh.on_odometry(3, {Vector3d(6, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(0.0));
  fresh.on_event(leave(1, 3), at(0.0));
  fresh.start_cycle();
  EXPECT_EQ(drain(fresh, 0.0), (std::vector<int>{0}));
}

TEST(AgentHost, TheCycleComesAtTheRateFromTheFirstTick) {
  AgentHost host = hovering({0});
  host.tick(at(0.0));
  EXPECT_FALSE(host.next(at(0.0)));
  host.tick(at(0.19));
  EXPECT_FALSE(host.next(at(0.19)));
  host.tick(at(0.2));
  EXPECT_EQ(host.next(at(0.2)), 0);
}

// Its vehicle is gone (a crash, a dead autopilot link): its plans must stop, so that dg-paas takes
// it as gone and the others close its slot, and come again when the vehicle reports again.
TEST(AgentHost, ADroneWhoseVehicleStoppedReportingIsNotReplannedUntilItReportsAgain) {
  AgentHost host({0, 1}, dg::planner::test::agent_params(), {5.0, 0.05, 1.0, 0.5, 10, 5.0, 15.0});
  const State hover{Vector3d(0, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()};
  host.on_odometry(0, hover, at(0.0));
  host.on_odometry(1, {Vector3d(2, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(0.0));
  host.on_odometry(0, hover, at(1.0));
  host.on_odometry(0, hover, at(0.2));  // older than the latest: no news
  host.start_cycle();
  EXPECT_EQ(drain(host, 1.0), (std::vector<int>{0}));
  host.on_odometry(1, {Vector3d(2, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(1.1));
  host.start_cycle();
  EXPECT_EQ(drain(host, 1.2), (std::vector<int>{0, 1}));
}

// One recorded input sequence, delivered as dg-agent does (through its listeners' inbox, drained
// between replans) and as the runner does (calls in lockstep): the same replans, the same plans.
using Input = std::variant<SwarmEvent, std::pair<int, State>, std::pair<int, dg::traj::Trajectory>>;
struct Timed {
  double t;
  Input input;
};

void deliver(AgentHost& h, const Timed& in) {
  if (const auto* e = std::get_if<SwarmEvent>(&in.input)) h.on_event(*e, at(in.t));
  if (const auto* o = std::get_if<std::pair<int, State>>(&in.input)) h.on_odometry(o->first, o->second, at(in.t));
  if (const auto* p = std::get_if<std::pair<int, dg::traj::Trajectory>>(&in.input))
    h.on_trajectory(p->first, p->second, at(in.t));
}

std::vector<Timed> recorded() {
  std::vector<Timed> seq;
  for (int id : {0, 1, 2})
    seq.push_back({0.0, std::pair<int, State>{id, {Vector3d(2.0 * id, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}}});
  seq.push_back({0.05, SwarmEvent{1, SwarmEvent::Kind::Join, {8}, {Vector3d(1, 1.2, 1.5)}, ""}});
  seq.push_back({0.25, std::pair<int, dg::traj::Trajectory>{7, moving({2.5, 0, 1.5}, {3, 0, 0}, 0.25)}});
  seq.push_back({0.45, leave(2, 1)});
  seq.push_back({0.50, std::pair<int, dg::traj::Trajectory>{8, moving({1, 1.2, 1.5}, {0, -2, 0}, 0.5)}});
  return seq;
}

struct Decision {
  int id;
  std::int64_t t0_ns;
  Vector3d end;
  bool operator==(const Decision& o) const { return id == o.id && t0_ns == o.t0_ns && end == o.end; }
};

TEST(AgentHost, FedThroughTheListenersInboxOrInLockstepItDecidesTheSame) {
  const std::vector<Timed> seq = recorded();
  const std::vector<double> cycles{0.0, 0.2, 0.4, 0.6};
  const auto decide = [&](bool via_inbox) {
    AgentHost host({0, 1, 2}, dg::planner::test::agent_params(), kHost);
    dg::util::Inbox<AgentHost> inbox;
    std::vector<Decision> out;
    std::size_t k = 0;
    for (double t : cycles) {
      host.start_cycle();
      for (; k < seq.size() && seq[k].t <= t + 0.1; ++k) {
        if (via_inbox)
          inbox.push([in = seq[k]](AgentHost& h) { deliver(h, in); });
        else
          deliver(host, seq[k]);
      }
      inbox.drain(host);
      for (std::optional<int> id; (id = host.next(at(t + 0.1))); inbox.drain(host)) {
        const auto r = host.replan(*id, at(t + 0.1));
        out.push_back({*id, r.t0_ns, where(r.result.trajectory, t + 2.0)});
      }
    }
    return out;
  };
  const std::vector<Decision> lockstep = decide(false), inbox = decide(true);
  EXPECT_EQ(lockstep, inbox);
  // And they are the decisions of the rules: drone 1 leaves at 0.45 s and replans no more; drone 2,
  // crossed by drone 7 at 0.25 s, replans first in the next cycle.
  ASSERT_GE(lockstep.size(), 7u);
  EXPECT_EQ(lockstep[3].id, 2);
  for (std::size_t i = 6; i < lockstep.size(); ++i) EXPECT_NE(lockstep[i].id, 1);
}

// The ground does not hear a host that plans its drone for unheard_restart_s (5 s) after dg-paas
// took it as gone, and is not taken back; a host that stalled (no plans meanwhile) and is taken back
// once it plans again is heard.
TEST(AgentHost, APlannedDroneTakenAsGoneAndNotTakenBackMeansTheGroundDoesNotHearTheHost) {
  AgentHost host = hovering({0, 1});
  const auto fly = [&](double from, double to) {
    for (double t = from; t < to + 1e-9; t += 0.2) {
      host.on_odometry(0, {Vector3d(0, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(t));
      host.on_odometry(1, {Vector3d(2, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(t));
      host.tick(at(t));
      drain(host, t);
    }
  };
  fly(0.0, 1.0);
  host.on_event(leave(1, 0, dg::formation::kReasonNeverHeard), at(1.0));
  fly(1.2, 6.0);
  EXPECT_TRUE(host.unheard_by_ground(at(6.0)).empty()) << "planned for 4.8 s of the 5 s";
  fly(6.2, 6.4);
  EXPECT_EQ(host.unheard_by_ground(at(6.4)), std::vector<int>{0});
  host.on_event({2, SwarmEvent::Kind::Join, {0}, {Vector3d(0, 0, 1.5)}, dg::formation::kReasonPlannerBack}, at(6.5));
  fly(6.6, 12.0);
  EXPECT_TRUE(host.unheard_by_ground(at(12.0)).empty()) << "taken back";

  // Stalled 4 s: taken as gone at its start, then 3 s of plans and taken back at the first that came.
  host.on_event(leave(3, 1, dg::formation::kReasonPlannerLost), at(13.0));
  fly(17.0, 19.8);
  EXPECT_TRUE(host.unheard_by_ground(at(19.8)).empty()) << "3 s of plans since the stall";
  host.on_event({4, SwarmEvent::Kind::Join, {1}, {Vector3d(2, 0, 1.5)}, dg::formation::kReasonPlannerBack}, at(19.9));
  fly(20.0, 30.0);
  EXPECT_TRUE(host.unheard_by_ground(at(30.0)).empty());

  // A drone that left on command, or whose host stopped planning it, is nobody's concern here.
  host.on_event(leave(5, 1, dg::formation::kReasonNeverHeard), at(30.0));
  host.on_event(leave(6, 1), at(30.1));
  fly(30.2, 40.0);
  EXPECT_TRUE(host.unheard_by_ground(at(40.0)).empty());
}

// A host that hears nothing at all 8 s (silent_start_s) after its start, or nothing of its own
// vehicles: no odometry 5 s (unheard_restart_s) after its drone's JOIN, or 5 s while matched with
// them. A vehicle that reported and is gone (unmatched) is no such sign.
TEST(AgentHost, NoOdometryFromItsVehiclesFor5sIsADeafHost) {
  AgentHost deaf({0, 1}, dg::planner::test::agent_params(), kHost);
  deaf.on_vehicle_writers(0, at(1.0));
  EXPECT_FALSE(deaf.deaf(at(8.9)));
  EXPECT_TRUE(deaf.deaf(at(9.0))) << "nothing at all since the start";

  AgentHost host({0, 1}, dg::planner::test::agent_params(), kHost);
  host.on_vehicle_writers(0, at(1.0));
  host.on_event({1, SwarmEvent::Kind::Join, {0, 1}, {Vector3d(0, 0, 1.5), Vector3d(2, 0, 1.5)}}, at(2.0));
  EXPECT_FALSE(host.deaf(at(6.9)));
  EXPECT_TRUE(host.deaf(at(7.0))) << "none since its drones' JOIN";
  host.on_vehicle_writers(2, at(7.0));
  host.on_odometry(1, {Vector3d(2, 0, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(7.1));
  EXPECT_FALSE(host.deaf(at(12.0)));
  EXPECT_TRUE(host.deaf(at(12.1))) << "matched, and 5 s since the last odometry";
  host.on_vehicle_writers(0, at(12.2));
  EXPECT_FALSE(host.deaf(at(40.0))) << "its vehicles are gone, not unheard";
}

// An emulated vehicle reports from its JOIN on: a host of joiners hears the swarm and waits, and a
// host whose drones all left on command expects nothing of them.
TEST(AgentHost, AHostOfJoinersOrOfLeaversIsNotDeaf) {
  AgentHost host({0, 1}, dg::planner::test::agent_params(), kHost);
  host.on_vehicle_writers(1, at(0.0));
  host.on_event({1, SwarmEvent::Kind::Join, {5, 6}, {Vector3d(0, 0, 1.5), Vector3d(2, 0, 1.5)}}, at(0.5));
  EXPECT_FALSE(host.deaf(at(30.0))) << "its drones have not joined yet";
  host.on_event({2, SwarmEvent::Kind::Join, {0, 1}, {Vector3d(0, 3, 1.5), Vector3d(2, 3, 1.5)}}, at(30.0));
  for (double t = 30.2; t < 40.0; t += 0.2) {
    host.on_odometry(0, {Vector3d(0, 3, 1.5), Vector3d::Zero(), Vector3d::Zero()}, at(t));
    EXPECT_FALSE(host.deaf(at(t)));
  }
  host.on_event(leave(3, 0), at(40.0));
  host.on_event(leave(4, 1), at(40.0));
  EXPECT_FALSE(host.deaf(at(60.0))) << "its drones left on command and their vehicles stopped reporting";
}

}  // namespace
