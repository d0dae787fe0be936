#include "expert/policy_demos.h"

#include <vector>

#include "actor/actor.h"
#include "model/compute_threads.h"
#include "model/policy_snapshot.h"

namespace rilo::expert {

DemoSummary RecordPolicyDemos(const std::string& policy_path, const DemoRecording& recording,
                              const std::function<void(uint64_t)>& progress) {
  if (recording.episodes == 0) throw InputError("episodes = 0; accepted: at least 1");
  model::UseOneComputeThread();
  const model::LoadedPolicy policy = model::ReadSnapshot(policy_path);
  actor::ActorConfig config;
  config.env = policy.env;
  config.env.reward = env::RewardKind::kSparse;
  config.num_envs = 64;
  config.epsilon = 0.0;
  config.greedy = true;
  config.seed = recording.seed;
  const model::PolicyNetworkConfig network = actor::NetworkConfigFor(policy.env, policy.network);
  actor::Actor actor(config, network);
  actor.ApplyUpdate(policy.weights);  // a fresh actor takes any version, 0 included

  RecordWriterOptions options;
  options.overwrite = recording.overwrite;
  const std::string env_name(env::GridKindName(policy.env.kind));
  const std::string moves(env::MoveStyleName(policy.env.moves));
  LogHeader header = trajlog::MakeHeader(env_name, moves, "rilo demos --expert " + policy_path,
                                         policy.env.size, policy.env.max_actions, recording.seed);
  header.set_requested_trajectories(recording.episodes);
  if (policy.env.kind == env::GridKind::kFull) {
    header.set_start_cells(std::string(env::StartCellsName(policy.env.start_cells)));
  } else {
    header.set_wall_rule(std::string(env::WallRuleName(policy.env.wall_rule)));
  }
  trajlog::TrajectoryLogWriter writer(recording.out, header, options);
  DemoSummary summary;
  summary.env = env_name;
  summary.moves = moves;
  std::vector<TrajectoryMessage> finished;
  Trajectory demo;
  uint64_t written = 0;
  while (written < recording.episodes) {
    if (recording.stop != nullptr && recording.stop->load()) {
      summary.interrupted = true;
      break;
    }
    actor.Step(&finished);
    for (TrajectoryMessage& m : finished) {
      if (written == recording.episodes) break;
      // States only: the layout, the positions and how it ended.
      demo.Clear();
      demo.mutable_layout()->Swap(m.mutable_trajectory()->mutable_layout());
      demo.mutable_positions()->Swap(m.mutable_trajectory()->mutable_positions());
      demo.set_outcome(m.trajectory().outcome());
      writer.Append(demo);
      summary.stats.Add(demo);
      ++written;
      if (progress) progress(written);
    }
    finished.clear();
  }
  writer.Close();
  summary.bytes = writer.bytes();
  return summary;
}

}  // namespace rilo::expert
