#include "discriminator_service/imitation_reward.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/check.h"
#include "common/error.h"

namespace rilo::discriminator {
namespace {

constexpr const char* kMethods = "csd, ssd, rtgd, atd";
constexpr const char* kNormalizations = "fixed, dynamic";

}  // namespace

ImitationMethod ParseImitationMethod(const std::string& name) {
  if (name == "csd") return ImitationMethod::kCsd;
  if (name == "ssd") return ImitationMethod::kSsd;
  if (name == "rtgd") return ImitationMethod::kRtgd;
  if (name == "atd") return ImitationMethod::kAtd;
  throw InputError("imitation method '" + name + "' is unknown; accepted: " + kMethods);
}

const char* ImitationMethodName(ImitationMethod method) {
  switch (method) {
    case ImitationMethod::kCsd:
      return "csd";
    case ImitationMethod::kSsd:
      return "ssd";
    case ImitationMethod::kRtgd:
      return "rtgd";
    case ImitationMethod::kAtd:
      return "atd";
  }
  return "?";
}

Normalization ParseNormalization(const std::string& name) {
  if (name == "fixed") return Normalization::kFixed;
  if (name == "dynamic") return Normalization::kDynamic;
  throw InputError("normalization '" + name + "' is unknown; accepted: " + kNormalizations);
}

const char* NormalizationName(Normalization normalization) {
  return normalization == Normalization::kFixed ? "fixed" : "dynamic";
}

void ValidatePairOptions(const PairOptions& options) {
  if (options.rtgd_min_gap < 1) {
    throw InputError("rtgd_min_gap = " + std::to_string(options.rtgd_min_gap) +
                     " is invalid; accepted: at least 1 (the paper uses 3)");
  }
  if (options.atd_pairs_per_step < 0) {
    throw InputError("atd_pairs_per_step = " + std::to_string(options.atd_pairs_per_step) +
                     " is invalid; accepted: 0 (all pairs) or a positive count");
  }
}

TrajectoryPairs BuildPairs(ImitationMethod method, int32_t num_states, const PairOptions& options,
                           Rng& rng) {
  RILO_CHECK_GE(num_states, 1);
  const int32_t m = num_states - 1;
  TrajectoryPairs out;
  out.step_begin.reserve(static_cast<size_t>(m) + 1);
  out.step_begin.push_back(0);
  std::vector<int32_t> others;  // ATD sampling: the candidate i of one step
  for (int32_t t = 1; t <= m; ++t) {
    switch (method) {
      case ImitationMethod::kCsd:
        out.pairs.push_back({t - 1, t});
        break;
      case ImitationMethod::kSsd:
        out.pairs.push_back({kZeroState, t});
        break;
      case ImitationMethod::kRtgd:
        if (t >= options.rtgd_min_gap) {
          const auto choices = static_cast<uint32_t>(t - options.rtgd_min_gap + 1);
          out.pairs.push_back({static_cast<int32_t>(rng.Uniform(choices)), t});
        }
        break;
      case ImitationMethod::kAtd:
        if (options.atd_pairs_per_step == 0 || options.atd_pairs_per_step >= m) {
          for (int32_t i = 0; i <= m; ++i) {
            if (i != t) out.pairs.push_back({i, t});
          }
        } else {
          // A partial Fisher-Yates shuffle: atd_pairs_per_step distinct i != t.
          others.clear();
          for (int32_t i = 0; i <= m; ++i) {
            if (i != t) others.push_back(i);
          }
          for (int32_t k = 0; k < options.atd_pairs_per_step; ++k) {
            const auto left = static_cast<uint32_t>(others.size()) - static_cast<uint32_t>(k);
            std::swap(others[static_cast<size_t>(k)],
                      others[static_cast<size_t>(k) + rng.Uniform(left)]);
            out.pairs.push_back({others[static_cast<size_t>(k)], t});
          }
        }
        break;
    }
    out.step_begin.push_back(static_cast<int32_t>(out.pairs.size()));
  }
  return out;
}

std::vector<double> StepScores(ImitationMethod method, const TrajectoryPairs& pairs,
                               std::span<const double> d) {
  RILO_CHECK_EQ(d.size(), pairs.pairs.size());
  const int32_t m = pairs.num_steps();
  std::vector<double> mu(static_cast<size_t>(m), 0.5);
  const double floor =
      method == ImitationMethod::kAtd && !d.empty()
          ? std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size())
          : 0.0;
  for (int32_t t = 1; t <= m; ++t) {
    const auto begin = static_cast<size_t>(pairs.step_begin[static_cast<size_t>(t) - 1]);
    const auto end = static_cast<size_t>(pairs.step_begin[static_cast<size_t>(t)]);
    if (begin == end) continue;
    double sum = 0.0;
    for (size_t k = begin; k < end; ++k) sum += 1.0 - std::max(d[k], floor);
    mu[static_cast<size_t>(t) - 1] = sum / static_cast<double>(end - begin);
  }
  return mu;
}

double UnnormalizedReward(double mu) { return -std::log(std::max(mu, kMinScore)); }

double NormalizeRewards(Normalization normalization, std::vector<std::vector<double>>* batch) {
  double offset = -std::log(0.5);
  double sum = 0.0;
  size_t count = 0;
  for (std::vector<double>& trajectory : *batch) {
    for (double& r : trajectory) {
      r = UnnormalizedReward(r);
      sum += r;
    }
    count += trajectory.size();
  }
  if (normalization == Normalization::kDynamic) {
    offset = count > 0 ? sum / static_cast<double>(count) : 0.0;
  }
  for (std::vector<double>& trajectory : *batch) {
    for (double& r : trajectory) r -= offset;
  }
  return offset;
}

}  // namespace rilo::discriminator
