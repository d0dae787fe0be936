// The interface every environment offers to actors, experts and tests. Public Reset/Step do
// the bookkeeping shared by all environments (action range, step counting, the step limit,
// episode end); each environment implements only DoReset/DoStep and writes observations into
// caller-owned buffers described by a spec queried once, so nothing is allocated per step.
// Thread safety: an Environment is used by one thread at a time.
#ifndef RILO_ENV_ENVIRONMENT_H_
#define RILO_ENV_ENVIRONMENT_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/rng.h"

namespace rilo::env {

// How an episode stands after a step.
enum class Outcome : uint8_t {
  kRunning,  // not finished
  kGoal,     // reached the goal
  kTrap,     // landed on a trap or wall, or outside the grid
  kTimeout,  // took one action more than allowed
};

const char* OutcomeName(Outcome outcome);

// The reward an environment pays: the task's own, or that plus a shaping toward the goal that
// only experts train on (grids: DenseRewardParams; doom-myway: DoomConfig.dense_scale).
enum class RewardKind {
  kSparse,  // the task's own reward (grids: +1 goal, -1 trap or timeout; doom-myway: +1 vest)
  kDense,   // sparse plus distance shaping
};

std::string_view RewardKindName(RewardKind kind);
// Throws InputError naming the value and the accepted names.
RewardKind ParseRewardKind(std::string_view name);

struct StepResult {
  float reward = 0.0f;
  Outcome outcome = Outcome::kRunning;
  bool done() const { return outcome != Outcome::kRunning; }
};

// Sizes of the observation buffers: a map of channels x height x width floats, then
// num_features floats (for grids, the agent's (x, y) in (0, 1)).
struct ObservationSpec {
  int channels = 0;
  int height = 0;
  int width = 0;
  int num_features = 0;
  size_t map_floats() const { return static_cast<size_t>(channels) * height * width; }
};

// Receives what a trajectory log keeps of an episode's states (StateRecord in
// env/observation_codec.h): each environment calls the members for its own fields only.
class StateRecorder {
 public:
  virtual ~StateRecorder() = default;
  // Grids: the map at reset, one byte per cell (GridLayout's encoding).
  virtual void Layout(int width, int height, std::string_view cells) = 0;
  // Grids: the agent's cell (row * width + col).
  virtual void Position(int32_t cell) = 0;
  // doom-myway: the player's pose as a log keeps it (floats; angle in degrees).
  virtual void Pose(float x, float y, float angle_degrees) = 0;
};

class Environment {
 public:
  virtual ~Environment() = default;
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  const ObservationSpec& observation_spec() const { return spec_; }
  int num_actions() const { return num_actions_; }
  // Actions allowed per episode: action number max_actions() + 1 ends it as a timeout.
  int max_actions() const { return max_actions_; }

  // Restarts the random stream; the same seed then gives the same episodes, byte for byte.
  void Seed(uint64_t seed) { rng_.Seed(seed); }
  // Starts a new episode drawn from the environment's random stream.
  void Reset();
  // Applies `action` (0 <= action < num_actions()) to a running episode.
  StepResult Step(int action);

  // Writes the current observation: spec.map_floats() floats to `map`, spec.num_features
  // floats to `features`.
  virtual void WriteObservation(float* map, float* features) const = 0;

  // What a trajectory log keeps: RecordEpisode the episode's static part (call it after a
  // reset), RecordState the current state (after the reset and after each step). The
  // environment's codec rebuilds from these exactly the observations WriteObservation wrote.
  virtual void RecordEpisode(StateRecorder& out) const = 0;
  virtual void RecordState(StateRecorder& out) const = 0;

  int steps() const { return steps_; }
  bool done() const { return done_; }
  uint64_t episodes() const { return episodes_; }

 protected:
  Environment(ObservationSpec spec, int num_actions, int max_actions, float timeout_reward);
  virtual void DoReset(Rng& rng) = 0;
  // Applies a valid action within the step limit.
  virtual StepResult DoStep(int action) = 0;
  // For environments that can be put into a given state (tests, log replay): marks a fresh
  // episode without drawing one.
  void BeginEpisode();

 private:
  ObservationSpec spec_;
  int num_actions_;
  int max_actions_;
  float timeout_reward_;
  Rng rng_;
  int steps_ = 0;
  bool done_ = true;
  uint64_t episodes_ = 0;
};

}  // namespace rilo::env

#endif  // RILO_ENV_ENVIRONMENT_H_
