#include "expert/policy_demos.h"

#include <algorithm>
#include <vector>

#include "actor/actor.h"
#include "actor/episode_quota.h"
#include "common/error.h"
#include "model/compute_threads.h"
#include "model/policy_snapshot.h"
#include "trajectory_log/state_record.h"

namespace rilo::expert {

DemoSummary RecordPolicyDemos(const std::string& policy_path, const DemoRecording& recording,
                              const std::function<void(uint64_t)>& progress) {
  if (recording.episodes == 0) throw InputError("episodes = 0; accepted: at least 1");
  model::UseOneComputeThread();
  const model::LoadedPolicy policy = model::ReadSnapshot(policy_path);
  actor::ActorConfig config;
  config.env = env::WithReward(policy.env, env::RewardKind::kSparse);
  if (recording.policy_spawn) {
    if (env::DoomOf(policy.env) == nullptr) {
      throw InputError("a spawn is for doom-myway experts; " + policy_path + " plays " +
                       env::EnvDescription(policy.env));
    }
    config.env = env::WithSpawn(config.env, *recording.policy_spawn);
  }
  config.num_envs = static_cast<int>(std::min<uint64_t>(64, recording.episodes));
  config.epsilon = 0.0;
  config.greedy = true;
  config.seed = recording.seed;
  const model::PolicyNetworkConfig network = actor::NetworkConfigFor(policy.env, policy.network);
  actor::Actor actor(config, network);
  actor.ApplyUpdate(policy.weights);  // a fresh actor takes any version, 0 included

  RecordWriterOptions options;
  options.overwrite = recording.overwrite;
  LogHeader header =
      trajlog::HeaderFor(config.env, "rilo demos --expert " + policy_path, recording.seed);
  header.set_requested_trajectories(recording.episodes);
  trajlog::TrajectoryLogWriter writer(recording.out, header, options);
  DemoSummary summary;
  summary.env = env::EnvName(policy.env);
  summary.moves = env::MovesName(policy.env);
  std::vector<TrajectoryMessage> finished;
  std::vector<int> finished_envs;
  // Each environment's first episodes, as many as its share: the first to finish would be
  // the shortest (actor/episode_quota.h), demos from the spawns nearest the goal.
  actor::EpisodeQuota quota(recording.episodes, config.num_envs);
  Trajectory demo;
  uint64_t written = 0;
  while (written < recording.episodes) {
    if (recording.stop != nullptr && recording.stop->load()) {
      summary.interrupted = true;
      break;
    }
    actor.Step(&finished, &finished_envs);
    for (size_t f = 0; f < finished.size(); ++f) {
      TrajectoryMessage& m = finished[f];
      if (!quota.Take(finished_envs[f])) continue;
      // States only: the layout and positions (grids) or poses (doom-myway), how it ended.
      demo.Clear();
      demo.mutable_layout()->Swap(m.mutable_trajectory()->mutable_layout());
      demo.mutable_positions()->Swap(m.mutable_trajectory()->mutable_positions());
      demo.mutable_poses()->Swap(m.mutable_trajectory()->mutable_poses());
      demo.set_outcome(m.trajectory().outcome());
      writer.Append(demo);
      summary.stats.Add(demo);
      ++written;
      if (progress) progress(written);
    }
    finished.clear();
    finished_envs.clear();
  }
  writer.Close();
  summary.bytes = writer.bytes();
  return summary;
}

}  // namespace rilo::expert
