#include "expert/demo_recorder.h"

#include "common/error.h"
#include "common/rng.h"
#include "env/grid_world.h"
#include "env/planner.h"

namespace rilo::expert {

DemoSummary RecordPlannerDemos(const DemoRecording& recording,
                               const std::function<void(uint64_t)>& progress) {
  if (recording.episodes == 0) throw InputError("episodes = 0; accepted: at least 1");
  env::GridWorld world(recording.env, DeriveSeed(recording.seed, 0));
  env::PlannerExpert planner(env::MoveRulesOf(world.config()), DeriveSeed(recording.seed, 1));
  RecordWriterOptions options;
  options.overwrite = recording.overwrite;
  LogHeader header =
      trajlog::MakeHeader(std::string(env::GridKindName(world.config().kind)),
                          std::string(env::MoveStyleName(world.config().moves)), recording.producer,
                          world.config().size, world.max_actions(), recording.seed);
  header.set_requested_trajectories(recording.episodes);
  if (world.config().kind == env::GridKind::kFull) {
    header.set_start_cells(std::string(env::StartCellsName(world.config().start_cells)));
  } else {
    header.set_wall_rule(std::string(env::WallRuleName(world.config().wall_rule)));
  }
  trajlog::TrajectoryLogWriter writer(recording.out, header, options);

  DemoSummary summary;
  summary.env = std::string(env::GridKindName(world.config().kind));
  summary.moves = std::string(env::MoveStyleName(world.config().moves));
  Trajectory trajectory;
  for (uint64_t episode = 0; episode < recording.episodes; ++episode) {
    if (recording.stop != nullptr && recording.stop->load()) {
      summary.interrupted = true;
      break;
    }
    world.Reset();
    planner.Plan(world.map());
    trajlog::BeginGridTrajectory(world.map(), &trajectory);
    env::StepResult result;
    do {
      result = world.Step(planner.Act(world.agent()));
      trajectory.add_positions(world.agent());
    } while (!result.done());
    trajectory.set_outcome(trajlog::ToProtoOutcome(result.outcome));
    writer.Append(trajectory);
    summary.stats.Add(trajectory);
    if (progress) progress(episode + 1);
  }
  writer.Close();
  summary.bytes = writer.bytes();
  summary.maps_redrawn = world.generator().redraws();
  return summary;
}

}  // namespace rilo::expert
