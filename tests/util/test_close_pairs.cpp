#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "util/close_pairs.hpp"

using dg::util::closest_pair;

namespace {

struct Brute {
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, int>> near;
};

Brute brute(const Eigen::Matrix3Xd& p, double reach) {
  Brute b;
  for (int i = 0; i < p.cols(); ++i)
    for (int j = i + 1; j < p.cols(); ++j) {
      const double d = (p.col(i) - p.col(j)).norm();
      b.best = std::min(b.best, d);
      if (d < reach) b.near.emplace_back(i, j);
    }
  return b;
}

}  // namespace

TEST(ClosePairs, TheClosestDistanceAndEveryPairWithinReachAreThoseOfAllPairs) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 300);
    std::uniform_real_distribution<double> spread(0.1, 30.0);
    const Eigen::Vector3d extent(spread(rng), spread(rng), trial % 3 == 0 ? 0.0 : spread(rng));
    Eigen::Matrix3Xd p = (Eigen::Matrix3Xd::Random(3, n).array().colwise() * extent.array()).matrix();
    if (trial % 5 == 0 && n > 1) p.col(n - 1) = p.col(0);  // a coincident pair
    if (trial % 7 == 0) p.row(0).setZero();                // every point on one plane across the x axis
    const double reach = std::uniform_real_distribution<double>(0.0, 3.0)(rng);
    std::vector<std::pair<int, int>> near;
    const double best = closest_pair(p, reach, &near);
    const Brute b = brute(p, reach);
    EXPECT_EQ(best, b.best) << "trial " << trial;
    std::sort(near.begin(), near.end());
    EXPECT_EQ(near, b.near) << "trial " << trial;
    EXPECT_EQ(closest_pair(p), b.best);
  }
}

TEST(ClosePairs, FewerThanTwoPointsHaveNoPair) {
  EXPECT_EQ(closest_pair(Eigen::Matrix3Xd(3, 0)), std::numeric_limits<double>::infinity());
  std::vector<std::pair<int, int>> near{{0, 1}};
  EXPECT_EQ(closest_pair(Eigen::Matrix3Xd::Zero(3, 1), 1.0, &near), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(near.empty());
}
