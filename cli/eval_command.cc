// rilo eval: play a trained policy and report success, steps and moves against the planner
// and an expert's move set.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <torch/torch.h>

#include "actor/actor.h"
#include "actor/evaluated_paths.h"
#include "actor/evaluation.h"
#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/error.h"
#include "common/file_util.h"
#include "common/png.h"
#include "common/progress.h"
#include "env/doom/level.h"
#include "env/doom/picture.h"
#include "env/doom/renderer.h"
#include "model/compute_threads.h"
#include "model/policy_snapshot.h"
#include "runner/training_run.h"

namespace rilo::cli {
namespace {

struct EvalFlags {
  std::string policy;
  uint64_t episodes = 1000;
  uint64_t seed = 12345;
  bool greedy = false;
  double epsilon = 0.0;
  std::string expert_moves;
  std::string tau = "auto";
  std::string against;
  std::string paths_out;
  std::string maps_from;
  std::string episode_png;
  std::string spawn;  // doom-myway: where episodes start; empty: the policy's own
  bool quiet = false;
};

// auto: 0 for a run folder whose config self-explores (its env-reward mode, the behaviour the
// paper's self-exploration trains for), else 1 (how the policy trained).
bool TauOf(const EvalFlags& f) {
  if (f.tau != "auto") return f.tau == "1";
  const std::filesystem::path config = std::filesystem::path(f.policy) / "config.pbtxt";
  if (!std::filesystem::is_directory(f.policy) || !std::filesystem::exists(config)) return true;
  return !runner::StoredTrainConfig(f.policy).self_explore();
}

void RunEval(const EvalFlags& f) {
  model::UseOneComputeThread();
  model::LoadedPolicy policy = model::ReadSnapshot(f.policy);
  const env::GridConfig* grid = env::GridOf(policy.env);
  if (!f.spawn.empty()) {
    if (grid) {
      throw InputError("--spawn is for doom-myway policies; " + f.policy + " plays " +
                       env::EnvDescription(policy.env));
    }
    policy.env = env::WithSpawn(policy.env, env::doom::ParseSpawnRule(f.spawn));
  }
  if (grid && !f.episode_png.empty()) {
    throw InputError("--episode-png is for doom-myway policies; a grid's paths: --paths-out");
  }
  if (!f.episode_png.empty() && std::filesystem::exists(f.episode_png)) {
    throw InputError("--episode-png " + f.episode_png + " exists; accepted: a new file");
  }
  if (!grid) {
    for (const auto& [flag, set] : {std::pair{"--expert-moves", !f.expert_moves.empty()},
                                    std::pair{"--against", !f.against.empty()},
                                    std::pair{"--paths-out", !f.paths_out.empty()},
                                    std::pair{"--maps-from", !f.maps_from.empty()}}) {
      if (set) {
        throw InputError(std::string(flag) + " is for grid policies; " + f.policy + " plays " +
                         env::EnvDescription(policy.env));
      }
    }
  }
  actor::EvaluationConfig config;
  config.episodes = f.episodes;
  config.seed = f.seed;
  config.greedy = f.greedy;
  config.epsilon = f.epsilon;
  config.tau = TauOf(f);
  if (!f.expert_moves.empty()) config.expert_moves = env::ParseMoveStyle(f.expert_moves);
  if (!f.maps_from.empty()) {
    config.maps = std::make_shared<std::vector<env::GridMap>>(actor::ReadPathsMaps(f.maps_from));
  }
  if (!f.paths_out.empty() && std::filesystem::exists(f.paths_out)) {
    throw InputError("--paths-out " + f.paths_out + " exists; accepted: a new file");
  }
  const model::PolicyNetworkConfig network = actor::NetworkConfigFor(policy.env, policy.network);
  std::optional<model::LoadedPolicy> other;
  if (!f.against.empty()) {
    other = model::ReadSnapshot(f.against);
    const env::GridConfig* theirs = env::GridOf(other->env);
    if (!theirs || theirs->kind != grid->kind || theirs->size != grid->size) {
      throw InputError("--against " + f.against + " plays " + env::EnvDescription(other->env) +
                       "; accepted: a policy of this one's map, " +
                       env::EnvDescription(policy.env));
    }
  }
  std::unique_ptr<ProgressReporter> progress;
  const uint64_t total = config.maps ? config.maps->size() : f.episodes;
  if (!f.quiet) progress = std::make_unique<ProgressReporter>("eval", total, "episodes");
  std::vector<actor::EvaluatedEpisode> episodes;
  const actor::EvaluationResult r = actor::Evaluate(
      policy.env, network, policy.weights, config,
      [&](uint64_t done) {
        if (progress) progress->Update(done);
      },
      other || !f.paths_out.empty() || !f.episode_png.empty() ? &episodes : nullptr);
  if (progress) progress->Finish(r.episodes);
  std::printf("policy %s: %s, version %lld, %llu env steps learned\n", f.policy.c_str(),
              env::EnvDescription(policy.env).c_str(),
              static_cast<long long>(policy.weights.version()),
              static_cast<unsigned long long>(policy.env_steps));
  std::printf("episodes %llu (%s, epsilon %.3f, tau %d, seed %llu)\n",
              static_cast<unsigned long long>(r.episodes), f.greedy ? "greedy" : "sampled",
              f.epsilon, config.tau ? 1 : 0, static_cast<unsigned long long>(f.seed));
  std::printf("success rate %.4f (goal %llu, trap %llu, timeout %llu)\n", r.success_rate(),
              static_cast<unsigned long long>(r.successes),
              static_cast<unsigned long long>(r.traps),
              static_cast<unsigned long long>(r.timeouts));
  if (r.successes > 0 && grid) {
    std::printf("mean steps on success %.3f, planner optimum %.3f on the same maps, ratio %.3f\n",
                r.mean_steps_on_success, r.mean_optimal_steps, r.steps_to_optimum);
  } else if (r.successes > 0) {
    std::printf("mean steps on success %.3f\n", r.mean_steps_on_success);
  }
  if (!grid) {
    std::printf(
        "mean steps over all episodes %.3f (a timeout counted with its steps, as the "
        "paper counts)\n",
        r.mean_steps);
  }
  if (config.expert_moves) {
    std::printf("moves outside the %s set: %.4f (%llu of %llu)\n", f.expert_moves.c_str(),
                r.outside_expert_share(), static_cast<unsigned long long>(r.moves_outside_expert),
                static_cast<unsigned long long>(r.moves));
  }
  std::vector<actor::EvaluatedEpisode> theirs;
  if (other) {
    // The other policy as an expert records its demos: greedy, no exploration, imitating.
    auto maps = std::make_shared<std::vector<env::GridMap>>();
    maps->reserve(episodes.size());
    for (const actor::EvaluatedEpisode& e : episodes) maps->push_back(e.map);
    actor::EvaluationConfig same;
    same.greedy = true;
    same.maps = maps;
    actor::Evaluate(other->env, actor::NetworkConfigFor(other->env, other->network), other->weights,
                    same, {}, &theirs);
    const actor::SameMapsComparison c = actor::CompareOnSameMaps(episodes, theirs);
    std::printf(
        "against %s (%s moves, greedy) on the same %llu maps: both solved %llu, only this "
        "policy %llu, only %s %llu\n",
        f.against.c_str(), env::MovesName(other->env).c_str(),
        static_cast<unsigned long long>(c.maps), static_cast<unsigned long long>(c.both_solved),
        static_cast<unsigned long long>(c.only_a), f.against.c_str(),
        static_cast<unsigned long long>(c.only_b));
    if (c.both_solved > 0) {
      std::printf("mean steps where both solved: %.3f against %.3f, ratio %.3f\n", c.a_mean_steps,
                  c.b_mean_steps, c.a_mean_steps / c.b_mean_steps);
    }
  }
  if (!f.episode_png.empty() && !episodes.empty()) {
    // The first finished episode: its path on the map, then every 8th frame and the last.
    const actor::EvaluatedEpisode& e = episodes.front();
    std::vector<env::doom::Pose> poses;
    for (size_t i = 0; i + 2 < e.poses.size(); i += 3) {
      poses.push_back({{e.poses[i], e.poses[i + 1]}, e.poses[i + 2]});
    }
    const env::doom::Level& level = env::doom::MyWayHome();
    env::doom::Renderer renderer(level, 160, 120);
    const RgbImage image = env::doom::DrawEpisode(level, poses, renderer);
    WriteFileAtomically(f.episode_png, EncodePng(image));
    std::printf("episode 1 (%s after %d steps) drawn to %s (%dx%d px)\n",
                e.success ? "the vest" : "no vest", e.steps, f.episode_png.c_str(), image.width,
                image.height);
  }
  if (!f.paths_out.empty()) {
    std::string text =
        "# rilo eval paths: POLICY EPISODE OUTCOME STEPS WIDTH HEIGHT CELLS POSITIONS\n";
    text += actor::FormatPaths(f.policy, episodes);
    if (other) text += actor::FormatPaths(f.against, theirs);
    WriteFileAtomically(f.paths_out, text);
    std::printf("paths of %zu episodes written to %s\n", episodes.size() + theirs.size(),
                f.paths_out.c_str());
  }
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("eval", "evaluate a trained policy");
  auto f = std::make_shared<EvalFlags>();
  cmd->add_option("--policy", f->policy, "run folder (holding policy.pb) or snapshot file")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--episodes", f->episodes, "episodes to play")
      ->check(UnsignedIn(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--seed", f->seed, "seed of the evaluation maps")
      ->check(UnsignedIn(0, UINT64_MAX))
      ->capture_default_str();
  cmd->add_flag("--greedy", f->greedy, "take the most probable action");
  cmd->add_flag("--quiet", f->quiet, "no progress display");
  cmd->add_option("--epsilon", f->epsilon, "random-action rate while evaluating")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--expert-moves", f->expert_moves,
                  "also report the share of moves outside this move style's set")
      ->check(CLI::IsMember(env::MoveStyleNames()));
  cmd->add_option("--tau", f->tau,
                  "the policy's tau input: 1 imitating, 0 free; auto: 0 for a self-exploring run")
      ->check(CLI::IsMember({"auto", "0", "1"}))
      ->capture_default_str();
  cmd->add_option("--against", f->against,
                  "also play this policy (run folder or snapshot of the same map, e.g. the "
                  "expert; greedy, as it records demos) on the same maps, and compare the "
                  "steps where both reach the goal")
      ->check(CLI::ExistingPath);
  cmd->add_option("--paths-out", f->paths_out,
                  "write every episode's map and path (and --against's) to this new file, a "
                  "line each (actor/evaluated_paths.h)");
  cmd->add_option("--maps-from", f->maps_from,
                  "play the maps of a --paths-out file (its first policy's), once each, "
                  "instead of --episodes drawn ones")
      ->check(CLI::ExistingFile);
  cmd->add_option("--episode-png", f->episode_png,
                  "doom-myway: draw the first finished episode (its path on the map, then every "
                  "8th frame and the last) to this new PNG file");
  cmd->add_option("--spawn", f->spawn,
                  "doom-myway: start the episodes here instead of at the policy's own spawn")
      ->check(CLI::IsMember(env::doom::SpawnRuleNames()));
  cmd->callback([f] { RunEval(*f); });
}

}  // namespace rilo::cli
