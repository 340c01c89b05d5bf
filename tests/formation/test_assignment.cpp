#include <gtest/gtest.h>

#include <random>
#include <set>

#include "checks.hpp"
#include "formation/assignment.hpp"

namespace dg::formation {
namespace {

using test::brute_force_cost;
using test::matching_cost;

// Square and rectangular cost matrices of three kinds: geometric (squared distances, what PAAS
// solves), uniform random, and small integers (many ties).
CostMatrix random_cost(int rows, int cols, int kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  CostMatrix c(rows, cols);
  std::vector<Eigen::Vector2d> a(rows), b(cols);
  for (auto& p : a) p = {u(rng), u(rng)};
  for (auto& p : b) p = {3 * u(rng), u(rng)};
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      c(i, j) = kind == 0 ? (a[i] - b[j]).squaredNorm() : kind == 1 ? u(rng) : std::floor(4 * u(rng));
  return c;
}

void expect_valid(const CostMatrix& c, const std::vector<int>& col_of_row) {
  ASSERT_EQ(col_of_row.size(), static_cast<std::size_t>(c.rows()));
  std::set<int> cols;
  int matched = 0;
  for (int j : col_of_row) {
    if (j < 0) continue;
    EXPECT_LT(j, c.cols());
    EXPECT_TRUE(cols.insert(j).second) << "column " << j << " used twice";
    ++matched;
  }
  EXPECT_EQ(matched, std::min(c.rows(), c.cols()));
}

TEST(Assignment, EqualsBruteForceUpToEight) {
  std::mt19937 rng(7);
  for (int n = 1; n <= 8; ++n)
    for (int kind = 0; kind < 3; ++kind)
      for (int trial = 0; trial < 5; ++trial) {
        const CostMatrix c = random_cost(n, n, kind, rng);
        const std::vector<int> a = solve_assignment(c);
        expect_valid(c, a);
        EXPECT_NEAR(matching_cost(c, a), brute_force_cost(c), 1e-12) << "n " << n << " kind " << kind;
      }
}

TEST(Assignment, RectangularEqualsBruteForce) {
  std::mt19937 rng(11);
  for (auto [rows, cols] : {std::pair{1, 5}, {3, 7}, {5, 8}, {7, 2}, {8, 5}, {6, 1}})
    for (int kind = 0; kind < 3; ++kind) {
      const CostMatrix c = random_cost(rows, cols, kind, rng);
      const std::vector<int> a = solve_assignment(c);
      expect_valid(c, a);
      EXPECT_NEAR(matching_cost(c, a), brute_force_cost(c), 1e-12) << rows << "x" << cols;
    }
}

TEST(Assignment, LargeGeometricIsCertifiedOptimal) {
  std::mt19937 rng(3);
  for (int kind = 0; kind < 3; ++kind) {
    const CostMatrix c = random_cost(150, 150, kind, rng);
    const std::vector<int> a = solve_assignment(c);
    expect_valid(c, a);
    EXPECT_TRUE(test::no_improving_cycle(c, a)) << "kind " << kind;
  }
}

TEST(Assignment, ClusteredAgentsFarFromTheirSlotsAreCertifiedOptimal) {
  // Every agent prefers the same slots: the hard case for augmenting paths and auctions alike.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 120;
  CostMatrix c(n, n);
  std::vector<Eigen::Vector2d> slots(n), agents(n);
  for (auto& s : slots) s = {10 * u(rng), 10 * u(rng)};
  for (auto& p : agents) p = Eigen::Vector2d(200, 0) + 0.1 * Eigen::Vector2d(u(rng), u(rng));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c(i, j) = (agents[i] - slots[j]).squaredNorm();
  const std::vector<int> a = solve_assignment(c);
  expect_valid(c, a);
  EXPECT_TRUE(test::no_improving_cycle(c, a));
}

TEST(Assignment, EmptyAndDegenerateSizes) {
  EXPECT_TRUE(solve_assignment(CostMatrix(0, 0)).empty());
  EXPECT_EQ(solve_assignment(CostMatrix(0, 3)).size(), 0u);
  EXPECT_EQ(solve_assignment(CostMatrix::Zero(3, 0)), (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(solve_assignment(CostMatrix::Constant(1, 1, 5.0)), std::vector<int>{0});
}

TEST(Assignment, RejectsNonFiniteCosts) {
  CostMatrix c = CostMatrix::Ones(3, 3);
  c(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_assignment(c), FormationError);
  c(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solve_assignment(c), FormationError);
}

}  // namespace
}  // namespace dg::formation
