// Only the drones on the formation's outline forward clouds: the hexagon's centre drone is inside.
#include <gtest/gtest.h>

#include "formation/outline.hpp"

using namespace dg::formation;

TEST(Outline, HexagonCentreIsInsideTheOthersAreOnTheHull) {
  std::vector<int> ids{0, 1, 2, 3, 4, 5, 6};
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < 7; ++i) at.emplace_back(0.3 * i, 0.0, 1.5);
  const Assignment a = solve_paas(builtin_shape("hexagon"), ids, at);
  int centre = -1;
  double nearest = 1e9;
  for (const auto& s : a.slots) {
    if (s.offset.head<2>().norm() >= nearest) continue;
    nearest = s.offset.head<2>().norm();
    centre = s.agent;
  }
  ASSERT_LT(nearest, 0.05 * a.r0) << "the hexagon of 7 has a centre slot";
  const auto outline = outline_agents(a);
  EXPECT_EQ(outline.size(), 6u);
  EXPECT_EQ(outline.count(centre), 0u);
}

TEST(Outline, SquareOf16KeepsItsSideAgentsAndDropsTheInnerFour) {
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < 16; ++i) {
    ids.push_back(i);
    at.emplace_back(i, 0.0, 1.5);
  }
  const Assignment a = solve_paas(builtin_shape("square"), ids, at);
  const auto outline = outline_agents(a);
  EXPECT_EQ(outline.size(), 12u);  // a 4 x 4 grid: corners and sides
}
