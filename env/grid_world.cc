#include "env/grid_world.h"

#include <algorithm>
#include <cstring>

#include "common/check.h"
#include "common/error.h"

namespace rilo::env {
namespace {

// kTrapsOfByte[b][i]: the encoding of a cell whose trap bit is bit i of b.
constexpr std::array<std::array<float, 8>, 256> MakeTrapTable() {
  std::array<std::array<float, 8>, 256> table{};
  for (unsigned b = 0; b < 256; ++b) {
    for (unsigned i = 0; i < 8; ++i) table[b][i] = ((b >> i) & 1u) ? kTrapValue : kEmptyValue;
  }
  return table;
}
constexpr auto kTrapsOfByte = MakeTrapTable();

}  // namespace

ObservationSpec GridObservationSpec(const GridConfig& config) {
  const int side = config.kind == GridKind::kFull ? config.size : config.view_size;
  return ObservationSpec{1, side, side, 2};
}

GridWorld::GridWorld(const GridConfig& config, uint64_t seed)
    : GridWorld(ValidateGridConfig(config), seed, Validated{}) {}

GridWorld::GridWorld(const GridConfig& validated, uint64_t seed, Validated)
    : Environment(GridObservationSpec(validated), NumActions(validated.moves),
                  validated.max_actions, -1.0f),
      config_(validated),
      generator_(config_),
      moves_(Moves(config_.moves)) {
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
  // Eight cells per table lookup; each row writes all 16 columns and the next row overwrites
  // what spilled past the width (plane_ has room for the last row's spill).
  float* cell = plane_.data();
  for (int r = 0; r < map_.height; ++r) {
    const unsigned traps = map_.traps.rows[r];
    std::memcpy(cell, kTrapsOfByte[traps & 0xffu].data(), 8 * sizeof(float));
    std::memcpy(cell + 8, kTrapsOfByte[traps >> 8].data(), 8 * sizeof(float));
    cell += map_.width;
  }
  plane_[map_.goal] = kGoalValue;
  if (config_.reward == RewardKind::kDense) ComputeDistances(map_, config_.moves, &distances_);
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
  const int to = map_.Cell(row, col);
  const int from = agent_;
  agent_ = to;
  agent_row_ = row;
  agent_col_ = col;
  if (to == map_.goal) return StepResult{1.0f, Outcome::kGoal};
  if (config_.reward == RewardKind::kSparse) return StepResult{0.0f, Outcome::kRunning};
  const DenseRewardParams& p = config_.dense;
  return StepResult{-p.step_cost + p.distance_scale * (ShapedDistance(from) - ShapedDistance(to)),
                    Outcome::kRunning};
}

void GridWorld::WriteObservation(float* map, float* features) const {
  RILO_CHECK_GE(agent_, 0) << "WriteObservation before Reset";
  const int row = agent_row_;
  const int col = agent_col_;
  if (config_.kind == GridKind::kFull) {
    std::memcpy(map, plane_.data(), sizeof(float) * static_cast<size_t>(map_.width * map_.height));
    map[agent_] = kAgentValue;
  } else {
    const int view = config_.view_size;
    const int half = view / 2;
    for (int i = 0; i < view; ++i) {
      const int r = row - half + i;
      for (int j = 0; j < view; ++j) {
        const int c = col - half + j;
        map[i * view + j] = map_.InGrid(r, c) ? plane_[map_.Cell(r, c)] : kTrapValue;
      }
    }
    map[half * view + half] = kAgentValue;
  }
  features[0] = (static_cast<float>(col) + 0.5f) / static_cast<float>(map_.width);
  features[1] = (static_cast<float>(row) + 0.5f) / static_cast<float>(map_.height);
}

}  // namespace rilo::env
