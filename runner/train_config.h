// The one config schema of a training run (proto/rilo/train_config.proto): defaults, the
// text-format file, validation with messages naming the field, and the conversion into the
// settings of each component. Thread safety: pure functions.
#ifndef RILO_RUNNER_TRAIN_CONFIG_H_
#define RILO_RUNNER_TRAIN_CONFIG_H_

#include <string>

#include "actor/actor.h"
#include "discriminator_service/discriminator_config.h"
#include "env/grid_config.h"
#include "env/registry/env_config.h"
#include "learner/learner.h"
#include "model/network_config.h"
#include "rilo/train_config.pb.h"

namespace rilo::runner {

// Every field set to its default.
TrainConfig DefaultTrainConfig();

// Merges a text-format file over `config`; throws InputError naming the file, line and
// column of a syntax error or unknown field.
void MergeTrainConfigFile(const std::string& path, TrainConfig* config);

// The text form, as --print-config shows it and runs store it (config.pbtxt).
std::string FormatTrainConfig(const TrainConfig& config);

// The environment's settings, validated; the other kind's fields must be unset.
env::EnvConfig EnvConfigOf(const TrainConfig& config);
// Makes a default config (DefaultTrainConfig) doom-myway's: its env settings, the grids'
// unset, and its networks (Pathak et al.'s policy, the paper's ViZDoom D).
void SetDoomDefaults(TrainConfig* config);
model::PolicyNetworkConfig NetworkConfigOf(const TrainConfig& config);
learner::LearnerConfig LearnerConfigOf(const TrainConfig& config);
// precision, with "auto" resolved for this CPU; throws InputError for bf16 on a CPU without it.
model::Precision PrecisionOf(const TrainConfig& config);
// learner_threads, with 0 resolved for this machine.
int LearnerThreadsOf(const TrainConfig& config);
// discriminator_threads with 0 resolved the same way.
int DiscriminatorThreadsOf(const TrainConfig& config);
actor::ActorConfig ActorConfigOf(const TrainConfig& config, int actor_id);
// The discriminator's settings (used only when config.demos() is set).
discriminator::DiscriminatorConfig DiscriminatorConfigOf(const TrainConfig& config);

// The streams TrainConfig.record names.
inline constexpr const char* kRecordLearnerTrajectories = "learner_trajectories";
inline constexpr const char* kRecordScoredTrajectories = "scored_trajectories";

// Checks every field (through each component's validation); throws InputError.
void ValidateTrainConfig(const TrainConfig& config);

// The most scorers a run may have (discriminator_scorers).
inline constexpr int kMaxScorers = 16;

}  // namespace rilo::runner

#endif  // RILO_RUNNER_TRAIN_CONFIG_H_
