// Greedy stamp association (TUM's associate.py). Stamps are multiples of 1/64 s where the tests compare
// differences exactly, so that no rounding decides a tie or a boundary.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "kazeslam/eval/association.hpp"

namespace kazeslam::eval {
namespace {

using Pairs = std::vector<StampPair>;

TEST(Association, MatchesEqualStampsOneToOne) {
  const std::vector<double> first = {1.0, 2.0, 3.0};
  const std::vector<double> second = {2.0, 3.0, 4.0};
  EXPECT_EQ(associate(first, second), (Pairs{{1, 0}, {2, 1}}));
}

TEST(Association, TakesTheClosestCandidateFirstAndUsesEachStampOnce) {
  // Candidates: (1, 0) at 4/64, (0, 0) at 6/64, (1, 1) at 6/64, (0, 1) at 16/64. The closest pair takes
  // first[1] and second[0], which leaves only (0, 1).
  const std::vector<double> first = {1.0, 1.0 + 10.0 / 64};
  const std::vector<double> second = {1.0 + 6.0 / 64, 1.0 + 16.0 / 64};
  EXPECT_EQ(associate(first, second, {.max_difference = 0.5}), (Pairs{{0, 1}, {1, 0}}));
  // With a tighter limit (0, 1) is no candidate, and first[0] stays unmatched.
  EXPECT_EQ(associate(first, second, {.max_difference = 0.2}), (Pairs{{1, 0}}));
}

TEST(Association, BreaksTiesBySmallerFirstThenSmallerSecondStamp) {
  const std::vector<double> one = {1.0};
  const std::vector<double> around = {1.0 - 8.0 / 64, 1.0 + 8.0 / 64};
  EXPECT_EQ(associate(one, around, {.max_difference = 0.25}), (Pairs{{0, 0}}));
  EXPECT_EQ(associate(around, one, {.max_difference = 0.25}), (Pairs{{0, 0}}));
}

TEST(Association, MaxDifferenceIsAStrictBound) {
  const std::vector<double> first = {1.0};
  const std::vector<double> at_bound = {1.25};
  const std::vector<double> below_bound = {1.25 - 1.0 / 64};
  EXPECT_TRUE(associate(first, at_bound, {.max_difference = 0.25}).empty());
  EXPECT_TRUE(associate(at_bound, first, {.max_difference = 0.25}).empty());
  EXPECT_EQ(associate(first, below_bound, {.max_difference = 0.25}), (Pairs{{0, 0}}));
  EXPECT_EQ(associate(first, at_bound, {.max_difference = 0.25 + 1.0 / 64}), (Pairs{{0, 0}}));
}

TEST(Association, DefaultMaxDifferenceIsTwentyMilliseconds) {
  const std::vector<double> first = {10.0, 20.0};
  const std::vector<double> second = {10.019, 20.021};
  EXPECT_EQ(associate(first, second), (Pairs{{0, 0}}));
}

TEST(Association, OffsetIsAddedToTheSecondStamps) {
  const std::vector<double> first = {100.0, 101.0, 102.0};
  const std::vector<double> second = {0.5, 1.5};
  EXPECT_EQ(associate(first, second, {.offset = 99.5}), (Pairs{{0, 0}, {1, 1}}));
  EXPECT_EQ(associate(first, second, {.offset = 100.5}), (Pairs{{1, 0}, {2, 1}}));
  EXPECT_TRUE(associate(first, second, {.offset = -99.5}).empty());
}

TEST(Association, EmptyListsGiveNoPairs) {
  const std::vector<double> none;
  const std::vector<double> some = {1.0, 2.0};
  EXPECT_TRUE(associate(none, none).empty());
  EXPECT_TRUE(associate(none, some).empty());
  EXPECT_TRUE(associate(some, none).empty());
}

TEST(Association, RejectsUnsortedStampsAndABadMaxDifference) {
  const std::vector<double> sorted = {1.0, 2.0};
  const std::vector<double> unsorted = {2.0, 1.0};
  EXPECT_THROW(associate(unsorted, sorted), std::invalid_argument);
  EXPECT_THROW(associate(sorted, unsorted), std::invalid_argument);
  EXPECT_THROW(associate(sorted, sorted, {.max_difference = 0.0}), std::invalid_argument);
}

// associate.py itself: every pair is a candidate.
Pairs associate_all_pairs(const std::vector<double>& first, const std::vector<double>& second, double max_difference) {
  std::vector<std::tuple<double, double, double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < first.size(); ++i) {
    for (std::size_t j = 0; j < second.size(); ++j) {
      const double difference = std::abs(first[i] - second[j]);
      if (difference < max_difference) candidates.emplace_back(difference, first[i], second[j], i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> first_used(first.size()), second_used(second.size());
  Pairs pairs;
  for (const auto& [difference, a, b, i, j] : candidates) {
    if (first_used[i] || second_used[j]) continue;
    first_used[i] = second_used[j] = true;
    pairs.push_back({i, j});
  }
  std::sort(pairs.begin(), pairs.end(), [](const StampPair& x, const StampPair& y) { return x.first < y.first; });
  return pairs;
}

// A 100 Hz ground truth and a jittered 30 Hz estimate with dropped frames, as in the TUM sequences.
void make_stamps(std::size_t ground_truth_count, std::vector<double>& ground_truth, std::vector<double>& estimate) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  std::bernoulli_distribution dropped(0.1);
  for (std::size_t k = 0; k < ground_truth_count; ++k) {
    ground_truth.push_back(1305031098.0 + 0.01 * static_cast<double>(k) + jitter(random));
  }
  const double end = ground_truth.back();
  for (double t = ground_truth.front() - 0.5; t < end + 0.5; t += 1.0 / 30) {
    if (!dropped(random)) estimate.push_back(t + jitter(random));
  }
}

TEST(Association, AgreesWithTheAllPairsDefinition) {
  std::vector<double> ground_truth, estimate;
  make_stamps(3000, ground_truth, estimate);
  const Pairs pairs = associate(ground_truth, estimate);
  EXPECT_GT(pairs.size(), 800u);
  EXPECT_EQ(pairs, associate_all_pairs(ground_truth, estimate, 0.02));
}

TEST(Association, HandlesAHundredThousandStamps) {
  std::vector<double> ground_truth, estimate;
  make_stamps(100000, ground_truth, estimate);
  const Pairs pairs = associate(ground_truth, estimate);
  EXPECT_GT(pairs.size(), estimate.size() * 9 / 10);
  for (const StampPair& pair : pairs) EXPECT_LT(std::abs(ground_truth[pair.first] - estimate[pair.second]), 0.02);
}

}  // namespace
}  // namespace kazeslam::eval
