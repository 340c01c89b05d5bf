#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "planner/global_path.hpp"
#include "support/wall_field.hpp"

namespace dg::planner {
namespace {

using Eigen::Vector3d;
using Update = GlobalPath::Update;

std::shared_ptr<const map::DistanceField> shared(map::DistanceField f) {
  return std::make_shared<const map::DistanceField>(std::move(f));
}

void expect_near(const Vector3d& a, const Vector3d& b, const char* what = "") {
  EXPECT_LE((a - b).norm(), 1e-9) << a.transpose() << " vs " << b.transpose() << " " << what;
}

TEST(GlobalPath, WithoutAMapTheStraightLineAndTheLookaheadAlongIt) {
  GlobalPath path({0.2, 0.1, 5.0}, Vector3d(4, 0, 1));
  EXPECT_EQ(path.update(nullptr, Vector3d(-4, 0, 1)), Update::Searched);
  ASSERT_EQ(path.path().size(), 2u);
  expect_near(path.reference(), Vector3d(1, 0, 1));
  expect_near(path.target(Vector3d(0, 1, 0), Vector3d(-4, 1, 1)), Vector3d(1, 1, 1));
  // The progress is the centre's nearest point on the path; near the end the reference is the goal.
  EXPECT_EQ(path.update(nullptr, Vector3d(-2, 0.5, 1)), Update::Kept);
  expect_near(path.reference(), Vector3d(3, 0, 1));
  path.update(nullptr, Vector3d(0, -0.5, 1));
  expect_near(path.reference(), Vector3d(4, 0, 1));
  expect_near(path.target(Vector3d(0, 1, 0), Vector3d(0, 0.5, 1)), Vector3d(4, 1, 1));
}

TEST(GlobalPath, SearchesAgainOnlyWhenANewMapBlocksThePath) {
  GlobalPath path({0.2, 0.1, 5.0}, Vector3d(4, -1, 1));
  path.update(nullptr, Vector3d(-4, -1, 1));
  const auto wall = shared(dg::test::wall_field(0.8, 2.4));  // opening y 0.8 .. 2.4
  EXPECT_EQ(path.update(wall, Vector3d(-3.5, -1, 1)), Update::Searched);
  expect_near(path.path().front(), Vector3d(-3.5, -1, 1));
  int crossings = 0;  // of the wall's plane x = 0, inside the opening
  const auto& p = path.path();
  for (std::size_t k = 1; k < p.size(); ++k)
    if (p[k - 1].x() < 0.0 && p[k].x() >= 0.0) {
      ++crossings;
      const double y = p[k - 1].y() + (p[k].y() - p[k - 1].y()) * -p[k - 1].x() / (p[k].x() - p[k - 1].x());
      EXPECT_GT(y, 1.1);
      EXPECT_LT(y, 2.1);
    }
  EXPECT_EQ(crossings, 1);
  const auto searched = path.path();
  EXPECT_EQ(path.update(wall, Vector3d(-3, -0.8, 1)), Update::Kept) << "the same map";
  EXPECT_EQ(path.update(shared(dg::test::wall_field(0.8, 2.4)), Vector3d(-3, -0.8, 1)), Update::Kept)
      << "a new map on which the path still holds";
  EXPECT_EQ(path.path(), searched);
  // The opening closes further up: the path ahead is blocked, searched again from the centre.
  EXPECT_EQ(path.update(shared(dg::test::wall_field(-1.4, 0.2)), Vector3d(-3, -0.8, 1)), Update::Searched);
  expect_near(path.path().front(), Vector3d(-3, -0.8, 1));
}

TEST(GlobalPath, NoPathKeepsTheLastOne) {
  GlobalPath path({0.2, 0.1, 5.0}, Vector3d(4, 0, 1));
  EXPECT_NEAR(path.clearance(), 0.3, 1e-12) << "no map, no voxels to allow for";
  const auto narrow = shared(dg::test::wall_field(-0.4, 0.4));  // keeps 0.4 m, less than the clearance
  EXPECT_EQ(path.update(narrow, Vector3d(-4, 0, 1)), Update::NoPath);
  EXPECT_NEAR(path.clearance(), 0.2 + 0.1 + 0.5 * std::sqrt(3.0) * 0.2, 1e-12);
  ASSERT_EQ(path.path().size(), 2u) << "the straight line when there was none";
  // Not blocked: the line through the opening keeps more than r_a, so it stays without a search.
  EXPECT_EQ(path.update(shared(dg::test::wall_field(-0.4, 0.4)), Vector3d(-3, 0, 1)), Update::Kept);
}

// A drone aims at its slot around the reference point while its straight way there is clear, else
// at the reference point itself, so the formation closes up into a gap.
TEST(GlobalPath, TargetsKeepTheirOffsetWhileTheWayThereIsClear) {
  GlobalPath path({0.2, 0.1, 5.0}, Vector3d(4, 1.6, 1));
  const auto wall = shared(dg::test::wall_field(0.8, 2.4));  // opening y 0.8 .. 2.4
  path.update(wall, Vector3d(-4, 1.6, 1));
  const Vector3d ref = path.reference();
  expect_near(ref, Vector3d(1, 1.6, 1));
  const auto target = [&](double dx, double dy) {
    const Vector3d offset(dx, dy, 0);
    return path.target(offset, Vector3d(-4, 1.6, 1) + offset);
  };
  expect_near(target(0.5, 0), ref + Vector3d(0.5, 0, 0));
  expect_near(target(0, 0.15), ref + Vector3d(0, 0.15, 0));  // fits the opening
  expect_near(target(0, 1.2), ref);                          // the wall is in the way
  expect_near(target(0, -1.2), ref);
  path.update(wall, Vector3d(1.5, 1.6, 1));  // past the wall: the reference is the goal
  expect_near(path.target(Vector3d(0, 1.2, 0), Vector3d(1.5, 2.0, 1)), Vector3d(4, 2.8, 1));
  expect_near(path.target(Vector3d(0, 1.2, 0), Vector3d(-0.5, 2.0, 1)), Vector3d(4, 1.6, 1),
              "a drone still behind the edge of the opening");
}

TEST(GlobalPath, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vector3d goal(4, 0, 1);
  EXPECT_THROW(GlobalPath({0.0, 0.1, 5.0}, goal), std::invalid_argument);
  EXPECT_THROW(GlobalPath({0.2, -0.1, 5.0}, goal), std::invalid_argument);
  EXPECT_THROW(GlobalPath({0.2, nan, 5.0}, goal), std::invalid_argument);
  EXPECT_THROW(GlobalPath({0.2, 0.1, 0.0}, goal), std::invalid_argument);
  EXPECT_THROW(GlobalPath({0.2, 0.1, 5.0}, Vector3d(nan, 0, 1)), std::invalid_argument);
  GlobalPath path({0.2, 0.1, 5.0}, goal);
  EXPECT_THROW(path.target(Vector3d::Zero(), Vector3d::Zero()), std::logic_error) << "before the first update";
  EXPECT_THROW(path.update(nullptr, Vector3d(nan, 0, 1)), std::invalid_argument);
  EXPECT_THROW(path.update(shared(dg::test::empty_field()), Vector3d(-9, 0, 1)), std::invalid_argument)
      << "centre outside the map";
}

}  // namespace
}  // namespace dg::planner
