#include "trajectory_log/state_record.h"

#include "env/registry/env_settings.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::trajlog {
namespace {

class TrajectoryRecorder final : public env::StateRecorder {
 public:
  explicit TrajectoryRecorder(Trajectory* trajectory) : t_(trajectory) {}
  void Layout(int width, int height, std::string_view cells) override {
    GridLayout* layout = t_->mutable_layout();
    layout->set_width(width);
    layout->set_height(height);
    layout->set_cells(std::string(cells));
  }
  void Position(int32_t cell) override { t_->add_positions(cell); }
  void Pose(float x, float y, float angle_degrees) override {
    t_->add_poses(x);
    t_->add_poses(y);
    t_->add_poses(angle_degrees);
  }

 private:
  Trajectory* t_;
};

}  // namespace

LogHeader HeaderFor(const env::EnvConfig& env, const std::string& producer, uint64_t seed) {
  const env::GridConfig* grid = env::GridOf(env);
  LogHeader header = MakeHeader(env::EnvName(env), env::MovesName(env), producer,
                                grid ? grid->size : 0, env::MaxActionsOf(env), seed);
  if (grid && grid->kind == env::GridKind::kFull) {
    header.set_start_cells(std::string(env::StartCellsName(grid->start_cells)));
  } else if (grid) {
    header.set_wall_rule(std::string(env::WallRuleName(grid->wall_rule)));
  } else {
    *header.mutable_doom() = env::DoomSettingsOf(*env::DoomOf(env));
  }
  return header;
}

env::StateRecord StateRecordOf(const Trajectory& trajectory) {
  env::StateRecord states;
  states.layout_width = trajectory.layout().width();
  states.layout_height = trajectory.layout().height();
  states.layout_cells = trajectory.layout().cells();
  states.positions = {trajectory.positions().data(),
                      static_cast<size_t>(trajectory.positions_size())};
  states.poses = {trajectory.poses().data(), static_cast<size_t>(trajectory.poses_size())};
  return states;
}

int StateCount(const Trajectory& trajectory) {
  return trajectory.positions_size() > 0 ? trajectory.positions_size()
                                         : trajectory.poses_size() / 3;
}

void RecordEpisodeStart(const env::Environment& environment, Trajectory* trajectory) {
  trajectory->Clear();
  TrajectoryRecorder out(trajectory);
  environment.RecordEpisode(out);
  environment.RecordState(out);
  trajectory->set_outcome(OUTCOME_RUNNING);
}

void RecordCurrentState(const env::Environment& environment, Trajectory* trajectory) {
  TrajectoryRecorder out(trajectory);
  environment.RecordState(out);
}

}  // namespace rilo::trajlog
