#include "env/grid_world.h"

#include <algorithm>
#include <cstring>

#include "common/check.h"
#include "common/error.h"

namespace rilo::env {

GridWorld::GridWorld(const GridConfig& config, uint64_t seed)
    : GridWorld(ValidateGridConfig(config), seed, Validated{}) {}

GridWorld::GridWorld(const GridConfig& validated, uint64_t seed, Validated)
    : Environment(GridObservationSpec(validated), NumActions(validated.moves),
                  validated.max_actions, -1.0f),
      config_(validated),
      generator_(config_),
      encoder_(config_),
      moves_(Moves(config_.moves)),
      rules_(MoveRulesOf(config_)) {
  if (rules_.walls_stop_jumps) {
    for (size_t a = 0; a < moves_.size(); ++a) paths_[a] = PathsOf(moves_[a]);
  }
  Seed(seed);
}

void GridWorld::DoReset(Rng& rng) {
  generator_.Generate(rng, &map_);
  PrepareEpisode();
}

void GridWorld::ResetTo(const GridMap& map) {
  if (map.width != config_.size || map.height != config_.size) {
    throw InputError("map is " + std::to_string(map.width) + "x" + std::to_string(map.height) +
                     " but this " + std::string(GridKindName(config_.kind)) + " world is " +
                     std::to_string(config_.size) + "x" + std::to_string(config_.size));
  }
  if (map.start < 0 || map.start >= map.width * map.height || map.IsTrap(map.start) ||
      map.start == map.goal) {
    throw InputError("map start cell " + std::to_string(map.start) +
                     " is not a free cell other than the goal");
  }
  map_ = map;
  PrepareEpisode();
  BeginEpisode();
}

void GridWorld::PrepareEpisode() {
  agent_ = map_.start;
  agent_row_ = map_.Row(agent_);
  agent_col_ = map_.Col(agent_);
  encoder_.SetMap(map_);
  if (config_.reward == RewardKind::kDense) ComputeDistances(map_, rules_, &distances_);
}

float GridWorld::ShapedDistance(int cell) const {
  const int cap = config_.dense.distance_cap;
  const uint16_t d = distances_.At(cell);
  return static_cast<float>(d == DistanceField::kUnreachable ? cap : std::min<int>(d, cap));
}

StepResult GridWorld::DoStep(int action) {
  const Move m = moves_[action];
  const int row = agent_row_ + m.drow;
  const int col = agent_col_ + m.dcol;
  if (!map_.InGrid(row, col) || map_.traps.Test(row, col)) {
    return StepResult{-1.0f, Outcome::kTrap};
  }
  if (rules_.walls_stop_jumps && !HasFreeWalk(map_, agent_row_, agent_col_, paths_[action])) {
    return StepResult{-1.0f, Outcome::kTrap};  // every way between leads over a wall
  }
  const int to = map_.Cell(row, col);
  const int from = agent_;
  agent_ = to;
  agent_row_ = row;
  agent_col_ = col;
  if (to == map_.goal) return StepResult{1.0f, Outcome::kGoal};
  if (config_.reward == RewardKind::kSparse) return StepResult{0.0f, Outcome::kRunning};
  const DenseRewardParams& p = config_.dense;
  return StepResult{-p.step_cost + p.distance_scale * (ShapedDistance(from) -
                                                       p.potential_discount * ShapedDistance(to)),
                    Outcome::kRunning};
}

void GridWorld::WriteObservation(float* map, float* features) const {
  RILO_CHECK_GE(agent_, 0) << "WriteObservation before Reset";
  encoder_.Write(agent_row_, agent_col_, map, features);
}

void GridWorld::RecordEpisode(StateRecorder& out) const {
  out.Layout(map_.width, map_.height, EncodeCells(map_));
}

void GridWorld::RecordState(StateRecorder& out) const {
  RILO_CHECK_GE(agent_, 0) << "RecordState before Reset";
  out.Position(agent_);
}

}  // namespace rilo::env
