// What the roles need of an environment's observations without knowing the environment: the
// observation's shape with the self-exploration bit's slot named, and a way to rebuild the
// observation of any state of a logged trajectory from the states the log keeps (a grid's
// layout and agent cells, doom-myway's poses). Each environment owns its codec; the actor, the
// learner and the discriminator write observations only through one, so adding an environment
// adds a codec, not a branch in each role.
// Thread safety: one codec per thread (Begin keeps per-trajectory state).
#ifndef RILO_ENV_OBSERVATION_CODEC_H_
#define RILO_ENV_OBSERVATION_CODEC_H_

#include <cstdint>
#include <span>
#include <string_view>

#include "env/environment.h"

namespace rilo::env {

// The states of one logged trajectory, as plain views into the record (which outlives them).
// Each environment reads its own fields and requires the others empty.
struct StateRecord {
  // Grids: the map at reset (GridLayout) and the agent's cell per state.
  int layout_width = 0;
  int layout_height = 0;
  std::string_view layout_cells;
  std::span<const int32_t> positions;
  // doom-myway: (x, y, angle in degrees) per state.
  std::span<const float> poses;
};

// The one convention for the self-exploration bit: the policy's features are the
// environment's, then tau.
inline int PolicyFeatures(const ObservationSpec& spec) { return spec.num_features + 1; }
inline int TauFeature(const ObservationSpec& spec) { return spec.num_features; }

class ObservationCodec {
 public:
  virtual ~ObservationCodec() = default;
  ObservationCodec(const ObservationCodec&) = delete;
  ObservationCodec& operator=(const ObservationCodec&) = delete;

  // The environment's own observation (its features exclude the tau bit).
  const ObservationSpec& spec() const { return spec_; }
  // The policy's features: the environment's, then the tau bit.
  int num_features() const { return PolicyFeatures(spec_); }
  // Where the tau bit sits among the policy's features.
  int tau_feature() const { return TauFeature(spec_); }

  // Checks `states` against this environment: throws InputError naming what is wrong, else
  // returns the number of states. Touches nothing of the codec's, so any thread may call it.
  virtual int Check(const StateRecord& states) const = 0;
  // Checks `states` and makes them the trajectory Write reads; returns the number of states.
  virtual int Begin(const StateRecord& states) = 0;
  // Writes the observation of state `s` (0 <= s < Begin's count) of the current trajectory:
  // spec().map_floats() floats to `map`, and spec().num_features floats to `features`.
  virtual void Write(int s, float* map, float* features) = 0;
  // As Write, for the policy: num_features() floats to `features`, tau in its slot.
  void WriteWithTau(int s, bool tau, float* map, float* features) {
    Write(s, map, features);
    features[tau_feature()] = tau ? 1.0f : 0.0f;
  }

 protected:
  explicit ObservationCodec(const ObservationSpec& spec) : spec_(spec) {}

 private:
  ObservationSpec spec_;
};

}  // namespace rilo::env

#endif  // RILO_ENV_OBSERVATION_CODEC_H_
