#include "actor/actor.h"

#include <torch/torch.h>

#include <cmath>
#include <random>

#include "common/check.h"
#include "common/error.h"
#include "env/grid_world.h"
#include "env/observation_codec.h"
#include "model/policy_network.h"
#include "model/weights.h"
#include "trajectory_log/state_record.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::actor {

void ValidateActorConfig(const ActorConfig& c) {
  if (c.num_envs < 1 || c.num_envs > 4096) {
    throw InputError("actor config: num_envs = " + std::to_string(c.num_envs) +
                     " is invalid; accepted: 1 to 4096");
  }
  if (!(c.epsilon >= 0.0 && c.epsilon <= 1.0)) {
    throw InputError("actor config: epsilon = " + std::to_string(c.epsilon) +
                     " is invalid; accepted: 0 to 1");
  }
  if (c.maps && c.maps->empty()) {
    throw InputError("actor config: an empty list of maps; accepted: at least one, or none");
  }
  if (c.maps && !env::GridOf(c.env)) {
    throw InputError("actor config: a list of maps for " + env::EnvName(c.env) +
                     "; accepted: maps for grid-f and grid-p only");
  }
}

model::PolicyNetworkConfig NetworkConfigFor(const env::EnvConfig& env,
                                            model::PolicyNetworkConfig sizes) {
  const env::EnvConfig valid = env::ValidateEnvConfig(env);
  const env::ObservationSpec spec = env::ObservationSpecOf(valid);
  sizes.height = spec.height;
  sizes.width = spec.width;
  sizes.in_channels = spec.channels;
  sizes.num_features = env::PolicyFeatures(spec);  // the env's (grids: x, y) and the tau bit
  sizes.num_actions = env::NumActionsOf(valid);
  sizes.encoder = env::DoomOf(valid) ? model::Encoder::kPixels : model::Encoder::kResidual;
  return sizes;
}

struct Actor::Impl {
  explicit Impl(const model::PolicyNetworkConfig& c) : net(c) {}
  model::PolicyNetwork net;
  model::RecurrentState state;
  torch::Tensor maps;      // model::MapShape(network, N)
  torch::Tensor features;  // [N, F]
};

Actor::Actor(const ActorConfig& config, const model::PolicyNetworkConfig& network)
    : config_(config),
      rng_(DeriveSeed(config.seed, 1000 + static_cast<uint64_t>(config.actor_id))) {
  ValidateActorConfig(config_);
  config_.env = env::ValidateEnvConfig(config_.env);
  impl_ = std::make_unique<Impl>(network);
  impl_->net->eval();
  const env::ObservationSpec spec = env::ObservationSpecOf(config_.env);
  RILO_CHECK_EQ(network.num_features, env::PolicyFeatures(spec));
  RILO_CHECK_EQ(network.num_actions, env::NumActionsOf(config_.env));
  const int n = config_.num_envs;
  impl_->maps = torch::zeros(model::MapShape(network, n));
  RILO_CHECK_EQ(static_cast<size_t>(impl_->maps[0].numel()), spec.map_floats());
  impl_->features = torch::zeros({n, network.num_features});
  impl_->state = impl_->net->InitialState(n);
  std::random_device device;
  incarnation_ = (static_cast<uint64_t>(device()) << 32) ^ device() ^ rng_.Next();
  running_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    envs_.push_back(env::MakeEnvironment(
        config_.env,
        DeriveSeed(config_.seed, static_cast<uint64_t>(config_.actor_id) * 65536 + i)));
    StartEpisode(i);
  }
}

Actor::~Actor() = default;

bool Actor::ApplyUpdate(const PolicyUpdate& update) {
  if (update.version() <= version_) return false;
  model::LoadWeights(update, impl_->net.ptr().get());
  version_ = update.version();
  success_rate_ = update.success_rate();
  for (int i = 0; i < config_.num_envs; ++i) {
    Trajectory* t = running_[i].mutable_trajectory();
    if (t->actions_size() > 0) continue;
    t->set_policy_version(version_);
    DrawTau(i);
  }
  return true;
}

void Actor::DrawTau(int i) {
  const bool tau = config_.self_explore ? rng_.UniformDouble() >= success_rate_ : config_.tau;
  running_[i].mutable_trajectory()->set_tau(tau);
}

void Actor::StartEpisode(int i) {
  env::Environment& world = *envs_[i];
  if (config_.maps) {  // grids only (ValidateActorConfig)
    static_cast<env::GridWorld&>(world).ResetTo(
        (*config_.maps)[episodes_started_ % config_.maps->size()]);
  } else {
    world.Reset();
  }
  ++episodes_started_;
  TrajectoryMessage& m = running_[i];
  trajlog::RecordEpisodeStart(world, m.mutable_trajectory());
  m.clear_behaviour_log_probs();
  DrawTau(i);
  m.mutable_trajectory()->set_policy_version(version_);
  if (impl_->state.h.defined()) {
    impl_->state.h[i].zero_();
    impl_->state.c[i].zero_();
  }
}

void Actor::Step(std::vector<TrajectoryMessage>* finished, std::vector<int>* finished_envs) {
  const int n = config_.num_envs;
  float* maps = impl_->maps.data_ptr<float>();
  float* features = impl_->features.data_ptr<float>();
  const size_t map_floats = static_cast<size_t>(impl_->maps[0].numel());
  const int64_t f = impl_->features.size(1);
  const int64_t tau = env::TauFeature(envs_[0]->observation_spec());
  for (int i = 0; i < n; ++i) {
    envs_[i]->WriteObservation(maps + i * map_floats, features + i * f);
    features[i * f + tau] = running_[i].trajectory().tau() ? 1.0f : 0.0f;
  }
  torch::Tensor probs;
  {
    torch::NoGradGuard no_grad;
    const model::PolicyOutput out = impl_->net->Step(impl_->maps, impl_->features, &impl_->state);
    probs = torch::softmax(out.logits, -1).contiguous();
  }
  const float* p = probs.data_ptr<float>();
  const int k = static_cast<int>(probs.size(1));
  const double eps = config_.epsilon;
  for (int i = 0; i < n; ++i) {
    const float* pi = p + static_cast<size_t>(i) * k;
    int action = 0;
    if (rng_.UniformDouble() < eps) {
      action = static_cast<int>(rng_.Uniform(static_cast<uint32_t>(k)));
    } else if (config_.greedy) {
      for (int a = 1; a < k; ++a) {
        if (pi[a] > pi[action]) action = a;
      }
    } else {
      double u = rng_.UniformDouble();
      action = k - 1;
      for (int a = 0; a < k; ++a) {
        u -= pi[a];
        if (u < 0) {
          action = a;
          break;
        }
      }
    }
    env::Environment& world = *envs_[i];
    const env::StepResult r = world.Step(action);
    ++env_steps_;
    Trajectory* t = running_[i].mutable_trajectory();
    t->add_actions(action);
    t->add_rewards(r.reward);
    trajlog::RecordCurrentState(world, t);
    running_[i].add_behaviour_log_probs(
        static_cast<float>(std::log((1.0 - eps) * pi[action] + eps / k)));
    if (r.done()) {
      t->set_outcome(trajlog::ToProtoOutcome(r.outcome));
      Stamp* stamp = running_[i].mutable_stamp();
      stamp->set_actor_id(config_.actor_id);
      stamp->set_incarnation(incarnation_);
      stamp->set_sequence(sequence_++);
      finished->push_back(std::move(running_[i]));
      if (finished_envs != nullptr) finished_envs->push_back(i);
      running_[i] = TrajectoryMessage();
      StartEpisode(i);
    }
  }
}

}  // namespace rilo::actor
