// The arithmetic of the imitation reward (paper section 3, Table 1), apart from the network:
// which pairs of states the discriminator D scores for each method, how D's outputs on those
// pairs become the score mu_t of each step, and the normalization of r_imt = -log mu_t. The
// discriminator service runs these around the network; they are pure functions over state
// indices and doubles, so that every method can be checked against hand-made D outputs.
//
// Indexing: a trajectory holds states s_0 .. s_m; reward step t = 1 .. m is the action that
// reached s_t, and its imitation reward is r_imt_t = Normalize(-log mu_t).
// Thread safety: pure functions; BuildPairs draws from the caller's Rng.
#ifndef RILO_DISCRIMINATOR_SERVICE_IMITATION_REWARD_H_
#define RILO_DISCRIMINATOR_SERVICE_IMITATION_REWARD_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/rng.h"

namespace rilo::discriminator {

enum class ImitationMethod {
  kCsd,   // consecutive states (s_{t-1}, s_t)
  kSsd,   // single state (s_t, 0)
  kRtgd,  // random time gap (s_rho(t), s_t), rho(t) <= t - min_gap
  kAtd,   // all pairs (s_i, s_t), i != t, with D clamped from below at the mean pair score
};

enum class Normalization {
  kFixed,    // subtract -log 0.5 (0.5: the score of an undecided D)
  kDynamic,  // subtract the mean of -log mu over the batch being scored
};

// Parse throws InputError naming the value and the accepted names.
ImitationMethod ParseImitationMethod(const std::string& name);
const char* ImitationMethodName(ImitationMethod method);
Normalization ParseNormalization(const std::string& name);
const char* NormalizationName(Normalization normalization);

// SSD's second state: the all-zero state.
inline constexpr int32_t kZeroState = -1;

struct StatePair {
  int32_t first;   // a state index, or kZeroState
  int32_t second;  // a state index
  bool operator==(const StatePair&) const = default;
};

struct PairOptions {
  // RTGD: rho(t) is drawn uniformly from [0, t - rtgd_min_gap]; steps t < rtgd_min_gap have no
  // earlier state far enough back and get no pair. The paper found 3 best and fixed it.
  int rtgd_min_gap = 3;
  // ATD: 0 scores every pair (s_i, s_t), i != t (m pairs per step). A positive value scores
  // that many distinct random i per step instead (the paper's remedy for long trajectories).
  int atd_pairs_per_step = 0;
};

// Throws InputError naming the field.
void ValidatePairOptions(const PairOptions& options);

// The pairs of one trajectory: step t's pairs are pairs[step_begin[t - 1], step_begin[t]).
struct TrajectoryPairs {
  std::vector<StatePair> pairs;
  std::vector<int32_t> step_begin;  // m + 1 offsets (a single zero when m = 0)
  int32_t num_steps() const { return static_cast<int32_t>(step_begin.size()) - 1; }
};

// `num_states` = m + 1 >= 1. Draws from `rng` for RTGD and sampled ATD only.
TrajectoryPairs BuildPairs(ImitationMethod method, int32_t num_states, const PairOptions& options,
                           Rng& rng);

// mu_t for t = 1 .. m, from D's output d[k] = D(pairs.pairs[k]) in (0, 1), D = 1 meaning
// "expert" (Table 1):
//   CSD, SSD, RTGD: mu_t = 1 - D(the step's pair);
//   ATD: mu_t = mean over the step's pairs of 1 - D*(s_i, s_t), D* = max(D, mean of all d of
//   the trajectory), so that the pairs D is most sure come from the learner (short-term
//   transitions that give away the action space) cost no more than an average pair.
// A step without pairs (RTGD's first steps) gets 0.5, the score of an undecided D.
std::vector<double> StepScores(ImitationMethod method, const TrajectoryPairs& pairs,
                               std::span<const double> d);

// mu_t is floored here before the log, so that a confident D gives a large but finite reward.
inline constexpr double kMinScore = 1e-6;

// r = -log(max(mu, kMinScore)).
double UnnormalizedReward(double mu);

// Turns each trajectory's scores mu_t into normalized rewards in place: -log mu_t minus
// -log 0.5 (fixed) or minus the mean of -log mu over all steps of all trajectories given
// (dynamic; then the batch's imitation rewards sum to zero). Returns the value subtracted.
double NormalizeRewards(Normalization normalization, std::vector<std::vector<double>>* batch);

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_IMITATION_REWARD_H_
