// A logged trajectory's states as an environment's observation codec reads them
// (env/observation_codec.h): the roles rebuild observations through this, not from the
// message's fields, so that they need not know which environment wrote it.
// Thread safety: a pure function; the views are valid while the message lives unchanged.
#ifndef RILO_TRAJECTORY_LOG_STATE_RECORD_H_
#define RILO_TRAJECTORY_LOG_STATE_RECORD_H_

#include "env/observation_codec.h"
#include "rilo/trajectory.pb.h"

namespace rilo::trajlog {

env::StateRecord StateRecordOf(const Trajectory& trajectory);

}  // namespace rilo::trajlog

#endif  // RILO_TRAJECTORY_LOG_STATE_RECORD_H_
