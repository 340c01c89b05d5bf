// dg-paas as a separate process: events in over DDS, assignments out; each event applied once, in
// order; bad input changes nothing; SIGTERM stops it cleanly.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "FormationAssignment.h"
#include "FormationShape.h"
#include "SwarmEvent.h"
#include "AgentTrajectory.h"
#include "dds/node.hpp"
#include "dds/samples.hpp"
#include "formation/shape.hpp"
#include "msgs/convert.hpp"
#include "support/child.hpp"

using namespace dg;
using namespace std::chrono_literals;

namespace {

class PaasService : public ::testing::Test {
 protected:
  void SetUp() override {
    test::private_domain(60);
    paas_ =
        std::make_unique<test::Child>("dg-paas", std::vector<std::string>{"--shape", "hexagon", "--log-level", "warn"});
    ASSERT_TRUE(paas_->started());
    node_ = std::make_unique<dds::Participant>(dds::NodeOptions("test-paas", msg::SENDER_TEST));
    events_ = node_->writer(dds::topic::SwarmEvent);
    shapes_ = node_->writer(dds::topic::FormationShape);
    assignments_ = node_->reader(dds::topic::FormationAssignment, [this](const msg::FormationAssignment& a) {
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(msgs::from_msg(a));
    });
    ASSERT_TRUE(events_->wait_for_readers(1, 20s)) << "dg-paas did not come up";
    // dg-paas gives a slot only to a drone it hears: one plan of each, stamped alike.
    for (int id = 0; id < 7; ++id) {
      plans_.push_back(node_->writer(dds::topic::AgentTrajectory, id));
      ASSERT_TRUE(plans_.back()->wait_for_readers(1, 20s));
      msg::AgentTrajectory m = test::agent_trajectory(id);
      m.agent(id);
      ASSERT_TRUE(plans_.back()->write(m));
    }
  }
  void TearDown() override { EXPECT_TRUE(paas_->stop()) << "dg-paas did not stop cleanly"; }

  void send(msg::SwarmEvent e) { ASSERT_TRUE(events_->write(e)); }
  msg::SwarmEvent event(unsigned long long id, msg::EventKind kind, std::vector<int> agents) {
    msg::SwarmEvent e;
    e.event_id(id);
    e.kind(kind);
    if (kind == msg::JOIN)
      for (int a : agents) {
        msg::Vec3 p;
        p.x(a);
        p.y(0.5 * a);
        p.z(1.5);
        e.positions().push_back(p);
      }
    e.agents(agents);
    e.reason("test");
    return e;
  }
  // Waits until `n` assignments have arrived (false on timeout).
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout = 10s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (received_.size() >= n) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  std::vector<formation::Assignment> received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  static std::vector<int> agents_of(const formation::Assignment& a) {
    std::vector<int> ids;
    for (const auto& s : a.slots) ids.push_back(s.agent);
    return ids;
  }

  std::unique_ptr<test::Child> paas_;
  std::unique_ptr<dds::Participant> node_;
  std::unique_ptr<dds::Writer<msg::SwarmEvent>> events_;
  std::unique_ptr<dds::Writer<msg::FormationShape>> shapes_;
  std::vector<std::unique_ptr<dds::Writer<msg::AgentTrajectory>>> plans_;
  std::unique_ptr<dds::Reader<msg::FormationAssignment>> assignments_;
  std::mutex mutex_;
  std::vector<formation::Assignment> received_;
};

}  // namespace

TEST_F(PaasService, EveryMembershipChangeGivesTheNextAssignmentExactlyOnce) {
  send(event(1, msg::JOIN, {0, 1, 2, 3, 4, 5, 6}));
  ASSERT_TRUE(wait_for(1));
  EXPECT_EQ(received()[0].seq, 1u);
  EXPECT_EQ(agents_of(received()[0]), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(received()[0].last_event_id, 1u);

  // Nothing here may change the assignment: a repeated event id, a duplicate join, an unknown
  // leave, and an event that fails validation (NaN position).
  send(event(1, msg::JOIN, {0, 1, 2, 3, 4, 5, 6}));
  send(event(2, msg::JOIN, {3}));
  send(event(3, msg::LEAVE, {42}));
  auto bad = event(4, msg::JOIN, {9});
  bad.positions()[0].y(std::numeric_limits<double>::quiet_NaN());
  send(bad);
  EXPECT_FALSE(wait_for(2, 1500ms)) << "an input that changes nothing produced an assignment";

  send(event(5, msg::LEAVE, {3}));
  ASSERT_TRUE(wait_for(2));
  const auto second = received()[1];
  EXPECT_EQ(second.seq, 2u);
  EXPECT_EQ(second.last_event_id, 5u);
  EXPECT_EQ(agents_of(second), (std::vector<int>{0, 1, 2, 4, 5, 6}));
  // At the published scale no two slots are closer than the safe spacing.
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < second.slots.size(); ++i)
    for (std::size_t j = i + 1; j < second.slots.size(); ++j) {
      Eigen::Vector3d d = second.slots[i].offset - second.slots[j].offset;
      d.head<2>() *= second.r / second.r0;
      closest = std::min(closest, d.norm());
    }
  EXPECT_GE(closest, second.l_s - 1e-9);

  msg::FormationShape square;
  msgs::to_msg(formation::builtin_shape("square"), square);
  ASSERT_TRUE(shapes_->write(square));
  ASSERT_TRUE(wait_for(3));
  EXPECT_EQ(received()[2].seq, 3u);
  EXPECT_EQ(agents_of(received()[2]), agents_of(second));
}
