#include "expert/demo_recorder.h"

#include "common/error.h"
#include "common/rng.h"
#include "env/doom/doom_world.h"
#include "env/doom/geodesic_agent.h"
#include "env/grid_world.h"
#include "env/planner.h"
#include "trajectory_log/state_record.h"

namespace rilo::expert {
namespace {

// Plays the recording's episodes in `world` with `act` (the next action of the current
// state; `reset` is called after each reset) and writes their states.
template <typename Reset, typename Act>
DemoSummary RecordScripted(const DemoRecording& recording, env::Environment& world, Reset reset,
                           Act act, const std::function<void(uint64_t)>& progress) {
  RecordWriterOptions options;
  options.overwrite = recording.overwrite;
  LogHeader header = trajlog::HeaderFor(recording.env, recording.producer, recording.seed);
  header.set_requested_trajectories(recording.episodes);
  trajlog::TrajectoryLogWriter writer(recording.out, header, options);
  DemoSummary summary;
  summary.env = env::EnvName(recording.env);
  summary.moves = env::MovesName(recording.env);
  Trajectory trajectory;
  for (uint64_t episode = 0; episode < recording.episodes; ++episode) {
    if (recording.stop != nullptr && recording.stop->load()) {
      summary.interrupted = true;
      break;
    }
    world.Reset();
    reset();
    trajlog::RecordEpisodeStart(world, &trajectory);
    env::StepResult result;
    do {
      result = world.Step(act());
      trajlog::RecordCurrentState(world, &trajectory);
    } while (!result.done());
    trajectory.set_outcome(trajlog::ToProtoOutcome(result.outcome));
    writer.Append(trajectory);
    summary.stats.Add(trajectory);
    if (progress) progress(episode + 1);
  }
  writer.Close();
  summary.bytes = writer.bytes();
  return summary;
}

void RequireEpisodes(const DemoRecording& recording) {
  if (recording.episodes == 0) throw InputError("episodes = 0; accepted: at least 1");
}

}  // namespace

DemoSummary RecordPlannerDemos(const DemoRecording& recording,
                               const std::function<void(uint64_t)>& progress) {
  RequireEpisodes(recording);
  const env::GridConfig* grid = env::GridOf(recording.env);
  if (!grid) {
    throw InputError("the planner expert plays grids; accepted for " + env::EnvName(recording.env) +
                     ": geodesic, or a trained policy");
  }
  env::GridWorld world(*grid, DeriveSeed(recording.seed, 0));
  env::PlannerExpert planner(env::MoveRulesOf(world.config()), DeriveSeed(recording.seed, 1));
  DemoSummary summary = RecordScripted(
      recording, world, [&] { planner.Plan(world.map()); },
      [&] { return planner.Act(world.agent()); }, progress);
  summary.maps_redrawn = world.generator().redraws();
  return summary;
}

DemoSummary RecordGeodesicDemos(const DemoRecording& recording,
                                const std::function<void(uint64_t)>& progress) {
  RequireEpisodes(recording);
  const env::doom::DoomConfig* doom = env::DoomOf(recording.env);
  if (!doom) {
    throw InputError("the geodesic expert plays doom-myway; accepted for " +
                     env::EnvName(recording.env) + ": planner, or a trained policy");
  }
  env::doom::DoomWorld world(*doom, DeriveSeed(recording.seed, 0));
  return RecordScripted(
      recording, world, [] {}, [&] { return env::doom::GeodesicAction(world); }, progress);
}

}  // namespace rilo::expert
