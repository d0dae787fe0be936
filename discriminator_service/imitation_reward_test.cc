#include "discriminator_service/imitation_reward.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "common/error.h"

namespace rilo::discriminator {
namespace {

std::vector<StatePair> StepPairs(const TrajectoryPairs& p, int t) {
  return {p.pairs.begin() + p.step_begin[static_cast<size_t>(t) - 1],
          p.pairs.begin() + p.step_begin[static_cast<size_t>(t)]};
}

TEST(BuildPairsTest, ConsecutiveAndSingleState) {
  Rng rng(1);
  const TrajectoryPairs csd = BuildPairs(ImitationMethod::kCsd, 4, {}, rng);
  EXPECT_EQ(csd.pairs, (std::vector<StatePair>{{0, 1}, {1, 2}, {2, 3}}));
  EXPECT_EQ(csd.step_begin, (std::vector<int32_t>{0, 1, 2, 3}));
  const TrajectoryPairs ssd = BuildPairs(ImitationMethod::kSsd, 4, {}, rng);
  EXPECT_EQ(ssd.pairs, (std::vector<StatePair>{{kZeroState, 1}, {kZeroState, 2}, {kZeroState, 3}}));
}

TEST(BuildPairsTest, SingleStateTrajectoryHasNoSteps) {
  Rng rng(1);
  for (ImitationMethod method : {ImitationMethod::kCsd, ImitationMethod::kSsd,
                                 ImitationMethod::kRtgd, ImitationMethod::kAtd}) {
    const TrajectoryPairs p = BuildPairs(method, 1, {}, rng);
    EXPECT_EQ(p.num_steps(), 0);
    EXPECT_TRUE(p.pairs.empty());
  }
}

TEST(BuildPairsTest, RandomTimeGapIsNeverBelowTheMinimum) {
  Rng rng(7);
  PairOptions options;
  options.rtgd_min_gap = 3;
  std::set<int32_t> seen_at_step_9;
  for (int trial = 0; trial < 2000; ++trial) {
    const TrajectoryPairs p = BuildPairs(ImitationMethod::kRtgd, 11, options, rng);
    ASSERT_EQ(p.num_steps(), 10);
    for (int t = 1; t <= 10; ++t) {
      const std::vector<StatePair> step = StepPairs(p, t);
      if (t < 3) {
        EXPECT_TRUE(step.empty()) << "step " << t;
        continue;
      }
      ASSERT_EQ(step.size(), 1u);
      EXPECT_EQ(step[0].second, t);
      EXPECT_GE(step[0].first, 0);
      EXPECT_LT(step[0].first, t);
      EXPECT_LE(step[0].first, t - 3) << "gap below 3 at step " << t;
      if (t == 9) seen_at_step_9.insert(step[0].first);
    }
  }
  // Every allowed earlier state is drawn: rho(9) ranges over 0..6.
  EXPECT_EQ(seen_at_step_9, (std::set<int32_t>{0, 1, 2, 3, 4, 5, 6}));
}

TEST(BuildPairsTest, AllPairsContainingEachStep) {
  Rng rng(1);
  const TrajectoryPairs p = BuildPairs(ImitationMethod::kAtd, 4, {}, rng);
  ASSERT_EQ(p.num_steps(), 3);
  EXPECT_EQ(StepPairs(p, 1), (std::vector<StatePair>{{0, 1}, {2, 1}, {3, 1}}));
  EXPECT_EQ(StepPairs(p, 2), (std::vector<StatePair>{{0, 2}, {1, 2}, {3, 2}}));
  EXPECT_EQ(StepPairs(p, 3), (std::vector<StatePair>{{0, 3}, {1, 3}, {2, 3}}));
}

TEST(BuildPairsTest, SampledAllPairsAreDistinctAndNeverTheStepItself) {
  Rng rng(3);
  PairOptions options;
  options.atd_pairs_per_step = 4;
  const TrajectoryPairs p = BuildPairs(ImitationMethod::kAtd, 30, options, rng);
  ASSERT_EQ(p.num_steps(), 29);
  for (int t = 1; t <= 29; ++t) {
    const std::vector<StatePair> step = StepPairs(p, t);
    ASSERT_EQ(step.size(), 4u);
    std::set<int32_t> firsts;
    for (const StatePair& pair : step) {
      EXPECT_EQ(pair.second, t);
      EXPECT_NE(pair.first, t);
      EXPECT_GE(pair.first, 0);
      EXPECT_LE(pair.first, 29);
      firsts.insert(pair.first);
    }
    EXPECT_EQ(firsts.size(), 4u) << "repeated pair at step " << t;
  }
  // A cap above the available pairs means all of them.
  options.atd_pairs_per_step = 10;
  EXPECT_EQ(BuildPairs(ImitationMethod::kAtd, 4, options, rng).pairs.size(), 9u);
}

TEST(StepScoresTest, SinglePairMethodsAreOneMinusD) {
  Rng rng(1);
  const TrajectoryPairs csd = BuildPairs(ImitationMethod::kCsd, 4, {}, rng);
  const std::vector<double> mu = StepScores(ImitationMethod::kCsd, csd, {{0.9, 0.2, 0.5}});
  ASSERT_EQ(mu.size(), 3u);
  EXPECT_DOUBLE_EQ(mu[0], 0.1);
  EXPECT_DOUBLE_EQ(mu[1], 0.8);
  EXPECT_DOUBLE_EQ(mu[2], 0.5);
}

TEST(StepScoresTest, RandomTimeGapStepsWithoutPairAreUndecided) {
  Rng rng(1);
  const TrajectoryPairs p = BuildPairs(ImitationMethod::kRtgd, 5, {}, rng);  // pairs at t = 3, 4
  ASSERT_EQ(p.pairs.size(), 2u);
  const std::vector<double> mu = StepScores(ImitationMethod::kRtgd, p, {{0.75, 0.25}});
  EXPECT_EQ(mu, (std::vector<double>{0.5, 0.5, 0.25, 0.75}));
}

TEST(StepScoresTest, AllPairsClampBelowTheMeanAndAverageOverOthers) {
  Rng rng(1);
  const TrajectoryPairs p = BuildPairs(ImitationMethod::kAtd, 3, {}, rng);
  // Pairs: t=1: (0,1), (2,1); t=2: (0,2), (1,2).
  ASSERT_EQ(p.pairs, (std::vector<StatePair>{{0, 1}, {2, 1}, {0, 2}, {1, 2}}));
  // Mean of the four scores: (0.9 + 0.1 + 0.6 + 0.4) / 4 = 0.5. The 0.1 and 0.4 pairs are
  // raised to 0.5; 0.9 and 0.6 are untouched.
  const std::vector<double> mu = StepScores(ImitationMethod::kAtd, p, {{0.9, 0.1, 0.6, 0.4}});
  ASSERT_EQ(mu.size(), 2u);
  EXPECT_DOUBLE_EQ(mu[0], ((1 - 0.9) + (1 - 0.5)) / 2);
  EXPECT_DOUBLE_EQ(mu[1], ((1 - 0.6) + (1 - 0.5)) / 2);
}

TEST(StepScoresTest, AllPairsWithoutAnyPairBelowTheMeanIsThePlainMean) {
  Rng rng(1);
  const TrajectoryPairs p = BuildPairs(ImitationMethod::kAtd, 3, {}, rng);
  const std::vector<double> mu = StepScores(ImitationMethod::kAtd, p, {{0.3, 0.3, 0.3, 0.3}});
  EXPECT_DOUBLE_EQ(mu[0], 0.7);
  EXPECT_DOUBLE_EQ(mu[1], 0.7);
}

TEST(NormalizeRewardsTest, FixedSubtractsMinusLogHalf) {
  std::vector<std::vector<double>> batch = {{0.5, 0.25}, {1.0}};
  const double offset = NormalizeRewards(Normalization::kFixed, &batch);
  EXPECT_DOUBLE_EQ(offset, std::log(2.0));
  EXPECT_NEAR(batch[0][0], 0.0, 1e-12);             // undecided D: no reward
  EXPECT_NEAR(batch[0][1], std::log(2.0), 1e-12);   // -log 0.25 - log 2
  EXPECT_NEAR(batch[1][0], -std::log(2.0), 1e-12);  // mu = 1: D sure it is the learner
}

TEST(NormalizeRewardsTest, DynamicSubtractsTheBatchMeanSoTheBatchSumsToZero) {
  std::vector<std::vector<double>> batch = {{0.5, 0.25}, {0.125}};
  const double offset = NormalizeRewards(Normalization::kDynamic, &batch);
  // -log mu = log 2, 2 log 2, 3 log 2: mean 2 log 2.
  EXPECT_NEAR(offset, 2 * std::log(2.0), 1e-12);
  EXPECT_NEAR(batch[0][0], -std::log(2.0), 1e-12);
  EXPECT_NEAR(batch[0][1], 0.0, 1e-12);
  EXPECT_NEAR(batch[1][0], std::log(2.0), 1e-12);
}

TEST(NormalizeRewardsTest, ConfidentDiscriminatorGivesAFiniteReward) {
  EXPECT_DOUBLE_EQ(UnnormalizedReward(0.0), -std::log(kMinScore));
  EXPECT_TRUE(std::isfinite(UnnormalizedReward(-1e-300)));
}

TEST(ParseTest, NamesRoundTripAndBadNamesListTheAccepted) {
  for (const char* name : {"csd", "ssd", "rtgd", "atd"}) {
    EXPECT_STREQ(ImitationMethodName(ParseImitationMethod(name)), name);
  }
  try {
    ParseImitationMethod("gail");
    FAIL() << "gail accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'gail'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("csd, ssd, rtgd, atd"), std::string::npos);
  }
  EXPECT_EQ(ParseNormalization("dynamic"), Normalization::kDynamic);
  EXPECT_THROW(ParseNormalization("batch"), InputError);
  PairOptions bad;
  bad.rtgd_min_gap = 0;
  EXPECT_THROW(ValidatePairOptions(bad), InputError);
}

}  // namespace
}  // namespace rilo::discriminator
