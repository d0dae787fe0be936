#include "learner/learner.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "common/shard_pool.h"
#include "learner/a2c_loss.h"
#include "learner/returns.h"
#include "learner/reward_assembly.h"
#include "learner/schedule.h"
#include "model/fused_adam.h"
#include "model/policy_network.h"
#include "model/replicas.h"
#include "model/weights.h"
#include "trajectory_log/state_record.h"

namespace rilo::learner {

void ValidateLearnerConfig(const LearnerConfig& c) {
  auto require = [](bool ok, const char* field, double value, const char* accepted) {
    if (!ok) {
      throw InputError(std::string("learner config: ") + field + " = " + std::to_string(value) +
                       " is invalid; accepted: " + accepted);
    }
  };
  require(c.gamma > 0 && c.gamma <= 1, "gamma", c.gamma, "(0, 1]");
  require(c.learning_rate > 0 && c.learning_rate < 1, "learning_rate", c.learning_rate, "(0, 1)");
  require(c.value_coef >= 0, "value_coef", c.value_coef, ">= 0");
  require(c.entropy_coef >= 0, "entropy_coef", c.entropy_coef, ">= 0");
  require(c.entropy_coef_end >= 0, "entropy_coef_end", c.entropy_coef_end, ">= 0");
  require(c.learning_rate_end > 0 && c.learning_rate_end < 1, "learning_rate_end",
          c.learning_rate_end, "(0, 1)");
  require(c.trace_lambda >= 0 && c.trace_lambda <= 1, "trace_lambda", c.trace_lambda, "[0, 1]");
  require(c.rho_bar > 0, "rho_bar", c.rho_bar, "> 0");
  require(c.c_bar > 0, "c_bar", c.c_bar, "> 0");
  require(c.value_clip > 0, "value_clip", c.value_clip, "> 0");
  require(c.grad_clip > 0, "grad_clip", c.grad_clip, "> 0");
  require(c.epsilon >= 0 && c.epsilon < 1, "epsilon", c.epsilon, "[0, 1)");
  require(c.success_rate_step > 0 && c.success_rate_step <= 1, "success_rate_step",
          c.success_rate_step, "(0, 1]");
  require(c.env_reward_weight >= 0 && std::isfinite(c.env_reward_weight), "env_reward_weight",
          c.env_reward_weight, ">= 0 (1: the env reward, 0: pure imitation)");
  const std::string thread_range = "1 to " + std::to_string(kMaxComputeThreads);
  require(c.compute_threads >= 1 && c.compute_threads <= kMaxComputeThreads, "compute_threads",
          c.compute_threads, thread_range.c_str());
  const std::string piece_range = "0 (one per compute thread) to " + std::to_string(kMaxShards);
  require(c.update_pieces >= 0 && c.update_pieces <= kMaxShards, "update_pieces", c.update_pieces,
          piece_range.c_str());
  require(c.unroll_length >= 0, "unroll_length", c.unroll_length,
          ">= 0 (0: whole episodes, n: optimizer steps every n actions)");
  require(c.imitation_weight >= 0 && std::isfinite(c.imitation_weight), "imitation_weight",
          c.imitation_weight, ">= 0 (the paper's lambda, 1)");
}

namespace {

// One shard's part of an update: its episodes' columns of the batch and what the two phases
// compute from them.
struct ShardWork {
  torch::Tensor columns;  // [B_shard]: the shard's episodes, indices into the batch
  torch::Tensor actions;  // [T, B_shard]
  torch::Tensor mask;
  model::PolicyOutput out;
  model::RecurrentState final_state;  // after the window's last row (unrolled LSTM updates)
  torch::Tensor log_pi;
  double max_abs_log_ratio = 0;
  torch::Tensor advantages;
  torch::Tensor value_targets;
  A2CLossTerms loss;
};

// The network's outputs for padded [T, B] episodes; `state` (LSTM head, optional) is where
// they start, replaced by the state after the last row.
model::PolicyOutput ShardForward(model::PolicyNetworkImpl& net, const torch::Tensor& maps,
                                 const torch::Tensor& features, const torch::Tensor& mask,
                                 model::RecurrentState* state) {
  net.train();
  if (net.config().head != model::HeadKind::kFeedForward) {
    return net.Sequence(maps, features, state);
  }
  // Episodes differ in length (grid-f: 1 to 26 steps, mean about 6 for a young policy), so
  // most of the padded [T, B] batch is padding: run the network on the real steps only and
  // scatter the outputs back.
  const int64_t t_len = maps.size(0);
  const int64_t b_size = maps.size(1);
  const torch::Tensor real = mask.flatten().nonzero().squeeze(1);
  model::RecurrentState none;
  const model::PolicyOutput packed = net.Step(maps.flatten(0, 1).index_select(0, real),
                                              features.flatten(0, 1).index_select(0, real), &none);
  model::PolicyOutput out;
  out.logits = torch::zeros({t_len * b_size, packed.logits.size(1)})
                   .index_copy(0, real, packed.logits)
                   .view({t_len, b_size, -1});
  out.values =
      torch::zeros({t_len * b_size}).index_copy(0, real, packed.values).view({t_len, b_size});
  return out;
}

// A batch as padded [T, B] tensors (maps and features with their trailing dimensions).
struct PaddedBatch {
  torch::Tensor maps, features, actions, rewards, behaviour, mask;
  std::vector<int64_t> lengths;  // actions of each episode
  // Unrolled LSTM updates: every episode's state at the current window's start.
  model::RecurrentState carried;
};

// What one window's optimizer step reports, summed into the update's metrics.
struct WindowResult {
  int64_t states = 0;
  double policy_loss = 0, value_loss = 0, entropy = 0;  // means over the window's states
  double grad_norm = 0;
  double max_abs_log_ratio = 0;
};

}  // namespace

struct Learner::Impl {
  Impl(const env::EnvConfig& env_config, const model::PolicyNetworkConfig& network, double lr,
       int threads, int piece_count)
      : env(env::ValidateEnvConfig(env_config)),
        observations(env::MakeObservationCodec(env)),
        net(network),
        optimizer(net->parameters(), torch::optim::AdamOptions(lr)),
        pool(threads, "rilo-learner") {
    RILO_CHECK_EQ(network.num_features, observations->num_features());
    for (int s = 1; s < piece_count; ++s) replicas.emplace_back(network);
  }

  model::PolicyNetworkImpl& NetOf(int shard) {
    return shard == 0 ? *net : *replicas[static_cast<size_t>(shard - 1)];
  }

  // The first `count` replicas take the master's weights.
  void SyncReplicas(int count) {
    for (int r = 0; r < count; ++r) model::CopyParameters(*net, *replicas[static_cast<size_t>(r)]);
  }

  // The master's gradients become the sum over itself and the first `count` replicas.
  void AddReplicaGradients(int count) {
    for (int r = 0; r < count; ++r) model::AddGradients(*replicas[static_cast<size_t>(r)], *net);
  }

  WindowResult LearnWindow(PaddedBatch& batch, int64_t t0, int64_t t1, const LearnerConfig& config,
                           const A2CLossOptions& loss_options);

  env::EnvConfig env;
  // The environment's codec: observations of logged states, the tau bit in its slot.
  std::unique_ptr<env::ObservationCodec> observations;
  model::PolicyNetwork net;                    // the master: Adam steps it; piece 0 computes on it
  std::vector<model::PolicyNetwork> replicas;  // pieces 1 ...: copies taken at each update
  // The batch's split, one network each; the pool's threads take the pieces as they come free.
  int pieces() const { return static_cast<int>(replicas.size()) + 1; }
  model::FusedAdam optimizer;
  ShardPool pool;
};

Learner::Learner(const env::EnvConfig& env, const model::PolicyNetworkConfig& network,
                 const LearnerConfig& config, uint64_t seed)
    : config_(config) {
  ValidateLearnerConfig(config_);
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(
      env, network, config_.learning_rate, config_.compute_threads,
      config_.update_pieces == 0 ? config_.compute_threads : config_.update_pieces);
}

Learner::~Learner() = default;

void Learner::MakePolicyUpdate(PolicyUpdate* update) const {
  model::SaveWeights(*impl_->net, update);
  update->set_version(version_);
  update->set_success_rate(static_cast<float>(v_));
}

void Learner::CheckTrajectory(const TrajectoryMessage& m) const {
  const Trajectory& t = m.trajectory();
  const int n = t.actions_size();
  const int states = impl_->observations->Check(trajlog::StateRecordOf(t));  // the env's: throws
  if (n < 1 || states != n + 1 || t.rewards_size() != n || m.behaviour_log_probs_size() != n) {
    throw InputError("trajectory with " + std::to_string(states) + " states, " + std::to_string(n) +
                     " actions, " + std::to_string(t.rewards_size()) + " rewards, " +
                     std::to_string(m.behaviour_log_probs_size()) +
                     " behaviour log-probs; expected n + 1, n, n, n with n >= 1");
  }
  const int num_actions = impl_->net->config().num_actions;
  for (int s = 0; s < n; ++s) {
    if (t.actions(s) < 0 || t.actions(s) >= num_actions) {
      throw InputError("trajectory action " + std::to_string(t.actions(s)) + " outside [0, " +
                       std::to_string(num_actions) + ")");
    }
    if (!std::isfinite(t.rewards(s)) || !std::isfinite(m.behaviour_log_probs(s)) ||
        m.behaviour_log_probs(s) > 0.0f) {
      throw InputError("trajectory step " + std::to_string(s) +
                       ": reward or behaviour log-probability is not a finite number (log <= 0)");
    }
  }
  if (t.imitation_rewards_size() != 0 && t.imitation_rewards_size() != n) {
    throw InputError("trajectory with " + std::to_string(n) + " actions carries " +
                     std::to_string(t.imitation_rewards_size()) +
                     " imitation rewards; expected none or one per action");
  }
  for (float r : t.imitation_rewards()) {
    if (!std::isfinite(r)) throw InputError("trajectory imitation reward is not a finite number");
  }
}

std::string Learner::SaveCheckpoint(const std::map<std::string, int64_t>& counters) const {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive policy;
  impl_->net->save(policy);
  archive.write("policy", policy);
  torch::serialize::OutputArchive optimizer;
  impl_->optimizer.save(optimizer);
  archive.write("optimizer", optimizer);
  archive.write("version", torch::tensor({version_}, torch::kInt64));
  archive.write("v", torch::tensor({v_}, torch::kFloat64));
  archive.write("learned_steps",
                torch::tensor({static_cast<int64_t>(learned_steps_)}, torch::kInt64));
  for (const auto& [name, value] : counters) {
    archive.write("counter." + name, torch::tensor({value}, torch::kInt64));
  }
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

std::map<std::string, int64_t> Learner::LoadCheckpoint(const std::string& bytes) {
  std::map<std::string, int64_t> counters;
  try {
    torch::serialize::InputArchive archive;
    std::istringstream in(bytes);
    archive.load_from(in);
    // Load into a fresh network first: Module::load would silently take tensors of another
    // shape, so shapes are compared before anything is copied.
    torch::serialize::InputArchive policy;
    archive.read("policy", policy);
    model::PolicyNetwork loaded(impl_->net->config());
    loaded->load(policy);
    torch::serialize::InputArchive optimizer;
    archive.read("optimizer", optimizer);
    model::CopyParametersChecked(*loaded, impl_->net.get(), "checkpoint");
    impl_->optimizer.load(optimizer);
    torch::Tensor version;
    archive.read("version", version);
    version_ = version.item<int64_t>();
    torch::Tensor v;
    archive.read("v", v);
    v_ = v.item<double>();
    torch::Tensor learned;
    archive.read("learned_steps", learned);
    learned_steps_ = static_cast<uint64_t>(learned.item<int64_t>());
    for (const std::string& key : archive.keys()) {
      if (key.rfind("counter.", 0) == 0) {
        torch::Tensor c;
        archive.read(key, c);
        counters[key.substr(8)] = c.item<int64_t>();
      }
    }
  } catch (const c10::Error& e) {
    throw InputError(std::string("checkpoint does not load: ") + e.what_without_backtrace());
  }
  return counters;
}

UpdateMetrics Learner::Update(const std::vector<TrajectoryMessage>& batch) {
  if (batch.empty()) throw InputError("learner update needs at least one trajectory");
  env::ObservationCodec& observations = *impl_->observations;
  const env::ObservationSpec spec = observations.spec();
  const int64_t b_size = static_cast<int64_t>(batch.size());
  int64_t t_len = 0;
  for (const TrajectoryMessage& m : batch) {
    CheckTrajectory(m);
    t_len = std::max<int64_t>(t_len, m.trajectory().actions_size());
  }
  const int64_t f = impl_->net->config().num_features;
  std::vector<int64_t> map_shape = model::MapShape(impl_->net->config(), b_size);
  map_shape.insert(map_shape.begin(), t_len);
  torch::Tensor maps = torch::zeros(map_shape);
  torch::Tensor features = torch::zeros({t_len, b_size, f});
  torch::Tensor actions = torch::zeros({t_len, b_size}, torch::kInt64);
  torch::Tensor rewards = torch::zeros({t_len, b_size});
  torch::Tensor behaviour = torch::zeros({t_len, b_size});
  torch::Tensor mask = torch::zeros({t_len, b_size});
  float* map_data = maps.data_ptr<float>();
  float* feature_data = features.data_ptr<float>();
  int64_t* action_data = actions.data_ptr<int64_t>();
  float* reward_data = rewards.data_ptr<float>();
  float* behaviour_data = behaviour.data_ptr<float>();
  float* mask_data = mask.data_ptr<float>();
  const auto map_floats = static_cast<int64_t>(spec.map_floats());

  UpdateMetrics metrics;
  int64_t successes = 0;
  double total_return = 0;
  const RewardWeights weights{config_.env_reward_weight, config_.imitation_weight};
  double total_imitation = 0;
  int64_t taus = 0, imitated = 0;
  double total_lag = 0;
  for (int64_t b = 0; b < b_size; ++b) {
    const TrajectoryMessage& m = batch[static_cast<size_t>(b)];
    const Trajectory& t = m.trajectory();
    observations.Begin(trajlog::StateRecordOf(t));  // checked by CheckTrajectory
    const int n = t.actions_size();
    const bool has_imitation = t.imitation_rewards_size() == n;
    taus += t.tau();
    imitated += t.tau() && has_imitation;
    for (int s = 0; s < n; ++s) {
      const int64_t at = s * b_size + b;
      observations.WriteWithTau(s, t.tau(), map_data + at * map_floats, feature_data + at * f);
      action_data[at] = t.actions(s);
      reward_data[at] = static_cast<float>(AssembledReward(weights, t, s));
      if (t.tau() && has_imitation) total_imitation += t.imitation_rewards(s);
      behaviour_data[at] = m.behaviour_log_probs(s);
      mask_data[at] = 1.0f;
      total_return += t.rewards(s);
    }
    const bool success = t.outcome() == OUTCOME_GOAL;
    successes += success;
    v_ += config_.success_rate_step * ((success ? 1.0 : 0.0) - v_);
    const int64_t lag = version_ - t.policy_version();
    total_lag += static_cast<double>(lag);
    metrics.max_policy_lag = std::max(metrics.max_policy_lag, lag);
    metrics.states += n;
  }

  // Rows [0, t_len) in windows of unroll_length actions (one window: the whole episodes).
  PaddedBatch padded{maps, features, actions, rewards, behaviour, mask, {}, {}};
  padded.lengths.resize(static_cast<size_t>(b_size));
  for (int64_t b = 0; b < b_size; ++b) {
    padded.lengths[static_cast<size_t>(b)] =
        batch[static_cast<size_t>(b)].trajectory().actions_size();
  }
  const int64_t window = config_.unroll_length > 0 ? config_.unroll_length : t_len;
  if (window < t_len && impl_->net->config().head != model::HeadKind::kFeedForward) {
    padded.carried = impl_->net->InitialState(b_size);
  }
  const double total = std::max(1.0, static_cast<double>(metrics.states));
  double grad_norms = 0;
  for (int64_t t0 = 0; t0 < t_len; t0 += window) {
    const double lr = LinearSchedule(config_.learning_rate, config_.learning_rate_end,
                                     config_.learning_rate_decay_steps, learned_steps_);
    const double entropy_coef = LinearSchedule(config_.entropy_coef, config_.entropy_coef_end,
                                               config_.entropy_decay_steps, learned_steps_);
    for (auto& group : impl_->optimizer.param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
    if (t0 == 0) {  // the schedules where the update began
      metrics.learning_rate = lr;
      metrics.entropy_coef = entropy_coef;
    }
    A2CLossOptions loss_options;
    loss_options.value_coef = config_.value_coef;
    loss_options.entropy_coef = entropy_coef;
    loss_options.huber_delta = config_.huber_delta;
    loss_options.behaviour_epsilon = config_.epsilon;
    const WindowResult w =
        impl_->LearnWindow(padded, t0, std::min(t0 + window, t_len), config_, loss_options);
    learned_steps_ += static_cast<uint64_t>(w.states);
    const double share = static_cast<double>(w.states) / total;
    metrics.policy_loss += w.policy_loss * share;
    metrics.value_loss += w.value_loss * share;
    metrics.entropy += w.entropy * share;
    metrics.max_abs_log_ratio = std::max(metrics.max_abs_log_ratio, w.max_abs_log_ratio);
    grad_norms += w.grad_norm;
    ++metrics.optimizer_steps;
  }
  ++version_;
  metrics.grad_norm = grad_norms / static_cast<double>(metrics.optimizer_steps);

  metrics.version = version_;
  metrics.episodes = b_size;
  metrics.success = static_cast<double>(successes) / static_cast<double>(b_size);
  metrics.v = v_;
  metrics.mean_length = static_cast<double>(metrics.states) / static_cast<double>(b_size);
  metrics.mean_return = total_return / static_cast<double>(b_size);
  metrics.tau_rate = static_cast<double>(taus) / static_cast<double>(b_size);
  metrics.mean_imitation_return =
      imitated > 0 ? total_imitation / static_cast<double>(imitated) : 0.0;
  metrics.policy_lag = total_lag / static_cast<double>(b_size);
  return metrics;
}

// One optimizer step on rows [t0, t1) of the episodes still running at t0. The data-parallel
// update: the episodes are split into pieces, each piece runs through its own copy of the
// network, forward and backward, on whichever compute thread is free, and the gradients are
// summed into the master network's in piece order. Every piece
// of the loss is per episode (V-trace runs along each episode, GroupNorm is per state) except
// the advantage normalization and the loss's mean, which use the whole window's statistics,
// so the summed gradient is the whole window's up to float rounding.
WindowResult Learner::Impl::LearnWindow(PaddedBatch& batch, int64_t t0, int64_t t1,
                                        const LearnerConfig& config,
                                        const A2CLossOptions& window_loss) {
  const int64_t t_len = batch.maps.size(0);
  std::vector<int64_t> running, window_lengths;
  WindowResult result;
  for (size_t b = 0; b < batch.lengths.size(); ++b) {
    if (batch.lengths[b] <= t0) continue;
    running.push_back(static_cast<int64_t>(b));
    window_lengths.push_back(std::min(batch.lengths[b], t1) - t0);
    result.states += window_lengths.back();
  }
  const std::vector<int64_t> bounds = ShardColumns(window_lengths, pieces());
  const int used = static_cast<int>(bounds.size()) - 1;
  std::vector<ShardWork> shards(static_cast<size_t>(used));
  if (used > 1) SyncReplicas(used - 1);
  // Piece s computes on network s in both phases, on whichever thread takes it: its backward
  // accumulates into the network its forward ran on, which no other piece touches.
  pool.RunQueue(used, [&](int s) {
    ShardWork& w = shards[static_cast<size_t>(s)];
    model::PolicyNetworkImpl& shard_net = NetOf(s);
    const auto first = static_cast<size_t>(bounds[static_cast<size_t>(s)]);
    const auto last = static_cast<size_t>(bounds[static_cast<size_t>(s) + 1]);
    const std::vector<int64_t> mine(running.begin() + static_cast<std::ptrdiff_t>(first),
                                    running.begin() + static_cast<std::ptrdiff_t>(last));
    w.columns = torch::tensor(mine, torch::kInt64);
    int64_t rows = 0;
    for (size_t i = first; i < last; ++i) rows = std::max(rows, window_lengths[i]);
    auto window = [&](const torch::Tensor& t) {
      return t.slice(0, t0, t0 + rows).index_select(1, w.columns);
    };
    w.actions = window(batch.actions);
    w.mask = window(batch.mask);
    model::RecurrentState state;
    if (batch.carried.h.defined()) {
      state = {batch.carried.h.index_select(0, w.columns),
               batch.carried.c.index_select(0, w.columns)};
    }
    w.out = ShardForward(shard_net, window(batch.maps), window(batch.features), w.mask,
                         state.h.defined() ? &state : nullptr);
    // V of the state after the window for the episodes that go on past it (rows == t1 - t0
    // then): the bootstrap of V-trace, and the LSTM state the next window starts from.
    torch::Tensor bootstrap;
    if (t1 < t_len && t0 + rows == t1) {
      std::vector<float> goes_on;
      for (int64_t b : mine) goes_on.push_back(batch.lengths[static_cast<size_t>(b)] > t1);
      torch::NoGradGuard no_grad;
      model::RecurrentState next = state;
      const model::PolicyOutput after =
          shard_net.Step(batch.maps[t1].index_select(0, w.columns),
                         batch.features[t1].index_select(0, w.columns), &next);
      bootstrap = after.values * torch::tensor(goes_on);
      if (state.h.defined()) w.final_state = {state.h.detach(), state.c.detach()};
    }
    w.log_pi = BehaviourLogProbs(w.out.logits, w.actions, config.epsilon);
    const torch::Tensor log_ratio = w.log_pi.detach() - window(batch.behaviour);
    w.max_abs_log_ratio = (log_ratio.abs() * w.mask).max().item<double>();
    const VTraceTargets targets =
        VTrace(log_ratio, window(batch.rewards), w.out.values.detach(), w.mask, config.gamma,
               config.rho_bar, config.c_bar, config.trace_lambda, bootstrap);
    w.advantages = targets.pg_advantages;
    w.value_targets = targets.vs.clamp(-config.value_clip, config.value_clip);
  });
  for (const ShardWork& w : shards) {
    if (!w.final_state.h.defined()) continue;
    batch.carried.h.index_copy_(0, w.columns, w.final_state.h);
    batch.carried.c.index_copy_(0, w.columns, w.final_state.c);
  }
  const double count = std::max(1.0, static_cast<double>(result.states));
  if (config.normalize_advantages) {
    double sum = 0;
    for (const ShardWork& w : shards) sum += (w.advantages * w.mask).sum().item<double>();
    const double mean = sum / count;
    double squares = 0;
    for (const ShardWork& w : shards) {
      squares += ((w.advantages - mean).pow(2) * w.mask).sum().item<double>();
    }
    const double scale = 1.0 / (std::sqrt(squares / count) + 1e-6);
    for (ShardWork& w : shards) w.advantages = (w.advantages - mean) * scale * w.mask;
  }
  A2CLossOptions loss_options = window_loss;
  loss_options.state_count = count;
  optimizer.zero_grad();
  pool.RunQueue(used, [&](int s) {
    ShardWork& w = shards[static_cast<size_t>(s)];
    if (s > 0) NetOf(s).zero_grad();
    w.loss = A2CLoss(w.out.logits, w.out.values, w.actions, w.advantages, w.value_targets, w.mask,
                     loss_options);
    w.loss.total.backward();
    w.out = {};  // the graph's tensors go with the thread that ran the backward
  });
  if (used > 1) AddReplicaGradients(used - 1);
  result.grad_norm = torch::nn::utils::clip_grad_norm_(net->parameters(), config.grad_clip);
  optimizer.step();
  for (const ShardWork& w : shards) {
    result.policy_loss += w.loss.policy.item<double>();
    result.value_loss += w.loss.value.item<double>();
    result.entropy += w.loss.entropy.item<double>();
    result.max_abs_log_ratio = std::max(result.max_abs_log_ratio, w.max_abs_log_ratio);
  }
  return result;
}

}  // namespace rilo::learner
