// A trained policy on disk (proto/rilo/policy.proto): the environment it acts in, the shape
// of its network, and its weights. Thread safety: pure functions.
#ifndef RILO_MODEL_POLICY_SNAPSHOT_H_
#define RILO_MODEL_POLICY_SNAPSHOT_H_

#include <string>

#include "env/registry/env_config.h"
#include "model/network_config.h"
#include "rilo/policy.pb.h"

namespace rilo::model {

struct LoadedPolicy {
  env::EnvConfig env;
  PolicyNetworkConfig network;
  PolicyUpdate weights;
  uint64_t env_steps = 0;
};

PolicySnapshot MakeSnapshot(const env::EnvConfig& env, const PolicyNetworkConfig& network,
                            const PolicyUpdate& weights, uint64_t env_steps);

// Writes atomically (temp file, fsync, rename, fsync the directory), framed with checksums
// (common/checked_file.h). Throws IoError.
void WriteSnapshot(const std::string& path, const PolicySnapshot& snapshot);

// Reads and checks a snapshot; `path` may be the file or a run folder holding policy.pb. A
// flipped byte or a cut file is refused (InputError); a bare snapshot from before the framing
// still loads, unverified. Throws IoError / InputError naming the file and the bad field.
LoadedPolicy ReadSnapshot(const std::string& path);

}  // namespace rilo::model

#endif  // RILO_MODEL_POLICY_SNAPSHOT_H_
