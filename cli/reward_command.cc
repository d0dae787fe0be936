// rilo reward: the imitation-reward arithmetic of one trajectory on D outputs the user gives
// (no network): the method's pairs, mu_t per step and r_imt under a normalization. Without
// --d it lists the pairs, in the order --d takes their scores.
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/error.h"
#include "common/rng.h"
#include "discriminator_service/imitation_reward.h"

namespace rilo::cli {
namespace {

struct RewardFlags {
  std::string method = "atd";
  std::string normalize = "fixed";
  int states = 4;
  std::string d;
  int rtgd_gap = 3;
  int atd_pairs = 0;
  uint64_t seed = 1;
};

std::vector<double> ParseScores(const std::string& text, size_t want) {
  std::istringstream in(text);
  std::vector<double> d;
  std::string item;
  while (in >> item) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(v > 0.0 && v < 1.0)) {
      throw InputError("--d: '" + item + "' is not a D output in (0, 1)");
    }
    d.push_back(v);
  }
  if (d.size() != want) {
    throw InputError("--d holds " + std::to_string(d.size()) + " scores; the " +
                     std::to_string(want) + " pairs of this trajectory need " +
                     std::to_string(want) + " (run without --d to list them)");
  }
  return d;
}

std::string StateName(int32_t s) {
  return s == discriminator::kZeroState ? "0" : "s" + std::to_string(s);
}

void RunReward(const RewardFlags& f) {
  using namespace discriminator;
  const ImitationMethod method = ParseImitationMethod(f.method);
  const Normalization normalization = ParseNormalization(f.normalize);
  if (f.states < 1) throw InputError("--states " + std::to_string(f.states) + ": at least 1");
  PairOptions options;
  options.rtgd_min_gap = f.rtgd_gap;
  options.atd_pairs_per_step = f.atd_pairs;
  ValidatePairOptions(options);
  Rng rng(f.seed);
  const TrajectoryPairs pairs = BuildPairs(method, f.states, options, rng);

  if (f.d.empty()) {
    std::printf("%s pairs of a trajectory s0..s%d, in the order --d takes D's scores:\n",
                ImitationMethodName(method), f.states - 1);
    for (int t = 1; t <= pairs.num_steps(); ++t) {
      std::printf("step %d:", t);
      for (int k = pairs.step_begin[t - 1]; k < pairs.step_begin[t]; ++k) {
        std::printf(" #%d (%s, %s)", k, StateName(pairs.pairs[k].first).c_str(),
                    StateName(pairs.pairs[k].second).c_str());
      }
      std::printf("%s\n", pairs.step_begin[t - 1] == pairs.step_begin[t] ? " none" : "");
    }
    return;
  }
  const std::vector<double> d = ParseScores(f.d, pairs.pairs.size());
  const std::vector<double> mu = StepScores(method, pairs, d);
  std::vector<std::vector<double>> rewards = {mu};
  const double offset = NormalizeRewards(normalization, &rewards);
  std::printf("%s, %s normalization (subtracts %.6f)\n", ImitationMethodName(method),
              NormalizationName(normalization), offset);
  std::printf("%-5s %-40s %10s %10s %10s\n", "step", "pairs = D", "mu_t", "-log mu_t", "r_imt");
  for (int t = 1; t <= pairs.num_steps(); ++t) {
    std::string shown;
    for (int k = pairs.step_begin[t - 1]; k < pairs.step_begin[t]; ++k) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s(%s,%s)=%.3g", shown.empty() ? "" : " ",
                    StateName(pairs.pairs[k].first).c_str(),
                    StateName(pairs.pairs[k].second).c_str(), d[k]);
      shown += buf;
    }
    if (shown.empty()) shown = "none (undecided: 0.5)";
    std::printf("%-5d %-40s %10.6f %10.6f %10.6f\n", t, shown.c_str(), mu[t - 1],
                UnnormalizedReward(mu[t - 1]), rewards[0][t - 1]);
  }
}

}  // namespace

void AddRewardCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "reward", "imitation rewards of one trajectory from D outputs you give (no network)");
  auto f = std::make_shared<RewardFlags>();
  cmd->add_option("--method", f->method, "csd, ssd, rtgd or atd")
      ->check(CLI::IsMember({"csd", "ssd", "rtgd", "atd"}))
      ->capture_default_str();
  cmd->add_option("--normalize", f->normalize, "fixed (-log 0.5) or dynamic (the mean)")
      ->check(CLI::IsMember({"fixed", "dynamic"}))
      ->capture_default_str();
  cmd->add_option("--states", f->states, "states in the trajectory, s0 .. s(N-1)")
      ->check(IntegerIn(1, 1000))
      ->capture_default_str();
  cmd->add_option("--d", f->d, "D's score of each pair, space-separated, in the listed order");
  cmd->add_option("--rtgd-gap", f->rtgd_gap, "RTGD: minimum gap of rho(t)")
      ->check(IntegerIn(1, 1000))
      ->capture_default_str();
  cmd->add_option("--atd-pairs", f->atd_pairs, "ATD: random pairs per step (0: all)")
      ->check(IntegerIn(0, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", f->seed, "seed of RTGD's and sampled ATD's draws")
      ->check(UnsignedIn(0, UINT64_MAX))
      ->capture_default_str();
  cmd->callback([f] { RunReward(*f); });
}

}  // namespace rilo::cli
