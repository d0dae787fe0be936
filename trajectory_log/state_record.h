// The bridge between an environment's states and a logged trajectory's fields, both ways:
// the actor records what the environment says of its states (env/environment.h
// StateRecorder), and the roles hand a logged trajectory's states to the environment's
// observation codec (env/observation_codec.h), so that neither needs to know which
// environment wrote it. Thread safety: pure functions; the views are valid while the message
// lives unchanged.
#ifndef RILO_TRAJECTORY_LOG_STATE_RECORD_H_
#define RILO_TRAJECTORY_LOG_STATE_RECORD_H_

#include <string>

#include "env/environment.h"
#include "env/observation_codec.h"
#include "env/registry/env_config.h"
#include "rilo/trajectory.pb.h"

namespace rilo::trajlog {

// A log header (MakeHeader) for episodes of `env`: its name, move style or action space, and
// its settings (a grid's size and limit, grid-f's start cells or grid-p's wall rule;
// doom-myway's DoomSettings).
LogHeader HeaderFor(const env::EnvConfig& env, const std::string& producer, uint64_t seed);

env::StateRecord StateRecordOf(const Trajectory& trajectory);

// The number of states a trajectory records (grids' positions, doom-myway's poses / 3),
// unchecked: the codec's Check is what vouches for them.
int StateCount(const Trajectory& trajectory);

// Clears `trajectory` and starts it at the environment's current (first) state: its static
// part, that state, outcome RUNNING.
void RecordEpisodeStart(const env::Environment& environment, Trajectory* trajectory);
// Appends the environment's current state.
void RecordCurrentState(const env::Environment& environment, Trajectory* trajectory);

}  // namespace rilo::trajlog

#endif  // RILO_TRAJECTORY_LOG_STATE_RECORD_H_
