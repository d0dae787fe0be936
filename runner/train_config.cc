#include "runner/train_config.h"

#include <algorithm>
#include <set>
#include <thread>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "common/error.h"
#include "common/file_util.h"
#include "common/rng.h"
#include "env/doom/renderer.h"
#include "model/compute_threads.h"
#include "runner/recipe.h"

namespace rilo::runner {
namespace {

class ErrorCollector final : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (first_.empty()) {
      first_ = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) +
               ": " + message;
    }
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

void Require(bool ok, const std::string& field, const std::string& value,
             const std::string& accepted) {
  if (!ok) {
    throw InputError("train config: " + field + " = " + value +
                     " is invalid; accepted: " + accepted);
  }
}

}  // namespace

TrainConfig DefaultTrainConfig() {
  const env::GridConfig grid;
  const model::PolicyNetworkConfig net;
  const actor::ActorConfig actor;
  const learner::LearnerConfig learner;
  TrainConfig c;
  c.set_recipe("rilo");
  c.set_env("grid-f");
  c.set_moves("4-way");
  c.set_size(grid.size);
  c.set_reward("auto");
  c.set_trap_probability(grid.trap_probability);
  c.set_max_actions(0);
  c.set_start_cells(std::string(env::StartCellsName(grid.start_cells)));
  c.set_wall_rule(std::string(env::WallRuleName(grid.wall_rule)));
  c.set_shaping("distance");
  c.set_input_encoding("planes");
  c.set_precision("fp32");
  c.set_conv_layers(net.conv_layers);
  c.set_channels(net.channels);
  c.set_norm_groups(net.norm_groups);
  c.set_head("auto");
  c.set_hidden(net.hidden);
  c.set_actors(1);
  c.set_envs_per_actor(actor.num_envs);
  c.set_epsilon(actor.epsilon);
  c.set_batch_episodes(64);
  c.set_gamma(learner.gamma);
  c.set_learning_rate(learner.learning_rate);
  c.set_value_coef(learner.value_coef);
  c.set_huber_delta(learner.huber_delta);
  c.set_trace_lambda(learner.trace_lambda);
  c.set_rho_bar(learner.rho_bar);
  c.set_c_bar(learner.c_bar);
  c.set_value_clip(learner.value_clip);
  c.set_grad_clip(learner.grad_clip);
  c.set_unroll_length(learner.unroll_length);
  c.set_max_policy_lag(20);
  c.set_success_rate_step(learner.success_rate_step);
  // The training recipe (docs/learning.md): a wide entropy bonus early that decays, and a
  // learning rate that decays over the run. Constant entropy 0.01 and lr 3e-4 plateaued at
  // 81% greedy success on grid-f 4-way after 2M steps; with these schedules 92.5% at 4M.
  c.set_entropy_coef(0.05);
  c.set_entropy_coef_end(0.005);
  c.set_entropy_decay_steps(1500000);
  c.set_learning_rate_end(3e-5);
  c.set_learning_rate_decay_steps(5000000);
  const discriminator::DiscriminatorConfig disc;
  c.set_imitation_method(discriminator::ImitationMethodName(disc.method));
  c.set_normalize(discriminator::NormalizationName(disc.normalization));
  c.set_self_explore(false);
  c.set_imitation_weight(learner.imitation_weight);
  c.set_env_reward_weight(learner.env_reward_weight);
  c.set_rtgd_min_gap(disc.pairs.rtgd_min_gap);
  c.set_atd_pairs_per_step(disc.pairs.atd_pairs_per_step);
  c.set_discriminator_learning_rate(disc.learning_rate);
  c.set_discriminator_hidden(disc.hidden);
  c.set_discriminator_channels(disc.channels);
  c.set_discriminator_batch(16);
  c.set_discriminator_train_episodes(disc.train_episodes);
  c.set_env_steps(5000000);
  c.set_seed(1);
  c.set_checkpoint_every(100);
  c.set_keep_checkpoints(3);
  c.set_record_file_mib(256);
  c.mutable_deployment()->set_peer_timeout_s(300);
  return c;
}

void MergeTrainConfigFile(const std::string& path, TrainConfig* config) {
  const std::string text = ReadFileToString(path);
  google::protobuf::TextFormat::Parser parser;
  ErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.MergeFromString(text, config)) {
    throw InputError(path + ": " + errors.first() +
                     " (fields: see proto/rilo/train_config.proto or rilo train --print-config)");
  }
}

namespace {

// Every field of `m` in declaration order, zeros and empty strings included: the text format
// alone leaves proto3 zeros out, and a file read back over the defaults (rilo actor --config
// RUN/config.pbtxt, or a saved --print-config) would then take the defaults' values for them
// (peer_timeout_s 0, "wait forever", came back as 300).
void PrintEveryField(const google::protobuf::Message& m,
                     const google::protobuf::TextFormat::Printer& printer,
                     const std::string& indent, std::string* out) {
  const google::protobuf::Descriptor* descriptor = m.GetDescriptor();
  const google::protobuf::Reflection* reflection = m.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* field = descriptor->field(i);
    if (!field->is_repeated() &&
        field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      *out += indent + field->name() + " {\n";
      PrintEveryField(reflection->GetMessage(m, field), printer, indent + "  ", out);
      *out += indent + "}\n";
      continue;
    }
    const int count = field->is_repeated() ? reflection->FieldSize(m, field) : 1;
    for (int k = 0; k < count; ++k) {
      std::string value;
      printer.PrintFieldValueToString(m, field, field->is_repeated() ? k : -1, &value);
      *out += indent + field->name() + ": " + value + "\n";
    }
  }
}

}  // namespace

std::string FormatTrainConfig(const TrainConfig& config) {
  const google::protobuf::TextFormat::Printer printer;
  std::string out;
  PrintEveryField(config, printer, "", &out);
  return out;
}

namespace {

// The fields of the other kind of environment must be unset: a value there would be ignored.
void RequireUnset(bool unset, const TrainConfig& c, const std::string& field,
                  const std::string& value) {
  Require(unset, field, value, "unset for " + c.env() + " (its settings are another env's)");
}

env::doom::DoomConfig DoomConfigOf(const TrainConfig& c, env::RewardKind reward) {
  RequireUnset(c.size() == 0, c, "size", std::to_string(c.size()));
  RequireUnset(c.trap_probability() == 0, c, "trap_probability",
               std::to_string(c.trap_probability()));
  RequireUnset(c.max_actions() == 0, c, "max_actions", std::to_string(c.max_actions()));
  RequireUnset(c.start_cells().empty(), c, "start_cells", c.start_cells());
  RequireUnset(c.wall_rule().empty(), c, "wall_rule", c.wall_rule());
  RequireUnset(c.shaping().empty(), c, "shaping", c.shaping());
  env::doom::DoomConfig d;
  auto names = [](const std::vector<std::string>& list) {
    std::string out;
    for (const std::string& n : list) out += (out.empty() ? "" : ", ") + n;
    return out;
  };
  try {
    d.actions = env::doom::ParseActionSpace(c.moves());
  } catch (const InputError&) {
    Require(false, "moves", c.moves(),
            names(env::doom::ActionSpaceNames()) + " (doom-myway's action spaces)");
  }
  try {
    d.spawn = env::doom::ParseSpawnRule(c.spawn());
  } catch (const InputError&) {
    Require(false, "spawn", c.spawn(), names(env::doom::SpawnRuleNames()));
  }
  // The policy's pixel encoder takes frames up to 256 a side (model/network_config.h).
  Require(c.frame_size() >= env::doom::kMinFrameSide && c.frame_size() <= 256, "frame_size",
          std::to_string(c.frame_size()), std::to_string(env::doom::kMinFrameSide) + " to 256");
  d.reward = reward;
  d.dense_scale = c.dense_scale();
  d.action_repeat = c.action_repeat();
  d.timeout_tics = c.timeout_tics();
  d.frame_width = c.frame_size();
  d.frame_height = c.frame_size();
  d.grey = c.grey();
  d.frame_stack = c.frame_stack();
  env::doom::ValidateDoomConfig(d);
  return d;
}

}  // namespace

void SetDoomDefaults(TrainConfig* c) {
  const env::doom::DoomConfig doom;
  c->set_env("doom-myway");
  c->set_moves(std::string(env::doom::ActionSpaceName(doom.actions)));
  c->clear_size();
  c->clear_trap_probability();
  c->clear_max_actions();
  c->clear_start_cells();
  c->clear_wall_rule();
  c->clear_shaping();
  c->set_spawn(std::string(env::doom::SpawnRuleName(doom.spawn)));
  c->set_action_repeat(doom.action_repeat);
  c->set_timeout_tics(doom.timeout_tics);
  c->set_frame_size(doom.frame_width);
  c->set_grey(doom.grey);
  c->set_frame_stack(doom.frame_stack);
  c->set_dense_scale(doom.dense_scale);
  // Pathak et al.'s A3C network: 4 convolutions of 32 at stride 2 with ELU, an LSTM of 256.
  c->set_conv_layers(4);
  c->set_channels(32);
  c->set_norm_groups(0);
  c->set_hidden(256);
  // The paper's ViZDoom D (appendix B): 3 convolutions, an MLP of 64, dynamic normalization.
  c->set_discriminator_conv_layers(3);
  c->set_discriminator_channels(32);
  c->set_discriminator_hidden(64);
  c->set_normalize("dynamic");
  // The paper trains the ViZDoom agents with Pathak et al.'s A3C: 20-action rollouts (here
  // windows of the batch's episodes, learner/learner.h unroll_length), Adam 1e-4 (constant),
  // gamma 0.99 (ViZDoom's default), raw advantages, an entropy bonus of 0.01, gradients
  // clipped at norm 40, value loss at half weight. With those and a dense reward ten times
  // the first one (DoomConfig::dense_scale 100, value targets clipped at 50 to hold its
  // returns), 4 environments and 4 episodes an update, the dense-spawn `single` expert
  // reached a training success of 1.0 by 1M env steps on both seeds tried; the grids' loss
  // (normalized advantages, their entropy schedule) rose to 0.41 and 0.77 and fell back on
  // the same two seeds (docs/learning.md, "Windows along long episodes").
  c->set_unroll_length(20);
  c->set_gamma(0.99);
  c->set_learning_rate(1e-4);
  c->set_learning_rate_end(1e-4);
  c->set_learning_rate_decay_steps(0);
  c->set_raw_advantages(true);
  c->set_entropy_coef(0.01);
  c->set_entropy_coef_end(0.01);
  c->set_entropy_decay_steps(0);
  c->set_grad_clip(40.0);
  c->set_value_coef(0.5);
  c->set_value_clip(50.0);
  // Episodes are up to 525 actions (grids': 25 to 50), so few of them make a batch: 4 of
  // 42x42 RGB frames are up to 2100 states, and with 4 environments an actor's episodes were
  // acted by weights about 2 updates old (16 and 16: about 5). ATD pairs each state with 8
  // random others instead of all (up to 275k pairs an episode), not tuned by measurement.
  c->set_batch_episodes(4);
  c->set_envs_per_actor(4);
  c->set_atd_pairs_per_step(8);
}

env::EnvConfig EnvConfigOf(const TrainConfig& c) {
  // "auto": dense shaping for an expert of its own, the paper's sparse reward when imitating.
  const env::RewardKind reward = env::ParseRewardKind(
      c.reward() == "auto" ? (c.demos().empty() ? "dense" : "sparse") : c.reward());
  if (c.env() == "doom-myway") return DoomConfigOf(c, reward);
  RequireUnset(c.spawn().empty(), c, "spawn", c.spawn());
  RequireUnset(c.action_repeat() == 0, c, "action_repeat", std::to_string(c.action_repeat()));
  RequireUnset(c.timeout_tics() == 0, c, "timeout_tics", std::to_string(c.timeout_tics()));
  RequireUnset(c.frame_size() == 0, c, "frame_size", std::to_string(c.frame_size()));
  RequireUnset(!c.grey(), c, "grey", "true");
  RequireUnset(c.frame_stack() == 0, c, "frame_stack", std::to_string(c.frame_stack()));
  RequireUnset(c.dense_scale() == 0, c, "dense_scale", std::to_string(c.dense_scale()));
  env::GridConfig g;
  g.kind = env::ParseGridKind(c.env());
  g.moves = env::ParseMoveStyle(c.moves());
  g.size = c.size();
  g.reward = reward;
  g.trap_probability = c.trap_probability();
  g.max_actions = c.max_actions();
  g.start_cells = env::ParseStoredStartCells(c.start_cells());
  g.wall_rule = env::ParseStoredWallRule(c.wall_rule());
  Require(c.shaping().empty() || c.shaping() == "distance" || c.shaping() == "potential", "shaping",
          c.shaping(), "distance, potential");
  if (c.shaping() == "potential") g.dense.potential_discount = static_cast<float>(c.gamma());
  return env::ValidateGridConfig(g);
}

model::Precision PrecisionOf(const TrainConfig& c) {
  // Configs written before the field existed have none: they computed in fp32.
  const std::string& p = c.precision().empty() ? std::string("fp32") : c.precision();
  Require(p == "fp32" || p == "bf16" || p == "auto", "precision", p, "fp32, bf16, auto");
  if (p == "fp32") return model::Precision::kFloat32;
  const bool bf16 = model::CpuHasBf16Compute();
  Require(bf16 || p == "auto", "precision", p,
          "fp32 or auto on this CPU (it has neither AVX512-BF16 nor AMX-BF16)");
  return bf16 ? model::Precision::kBFloat16 : model::Precision::kFloat32;
}

model::PolicyNetworkConfig NetworkConfigOf(const TrainConfig& c) {
  Require(c.input_encoding() == "planes" || c.input_encoding() == "paper", "input_encoding",
          c.input_encoding(), "planes, paper");
  Require(c.head() == "auto" || c.head() == "ff" || c.head() == "lstm", "head", c.head(),
          "auto, ff, lstm");
  const env::EnvConfig env = EnvConfigOf(c);
  const env::GridConfig* grid = env::GridOf(env);
  model::PolicyNetworkConfig n;
  n.input =
      c.input_encoding() == "planes" ? model::InputEncoding::kPlanes : model::InputEncoding::kPaper;
  n.conv_layers = c.conv_layers();
  n.channels = c.channels();
  n.norm_groups = c.norm_groups();
  n.precision = PrecisionOf(c);
  // "auto": an LSTM where the observation does not show the whole state (grid-p's view,
  // doom-myway's first-person frames).
  const bool lstm =
      c.head() == "lstm" || (c.head() == "auto" && !(grid && grid->kind == env::GridKind::kFull));
  n.head = lstm ? model::HeadKind::kLstm : model::HeadKind::kFeedForward;
  n.hidden = c.hidden();
  n = actor::NetworkConfigFor(env, n);
  model::ValidatePolicyNetworkConfig(n);
  return n;
}

namespace {

// A role's threads setting: 0 is two on a machine of two cores or more, else one.
int ThreadsOf(int32_t requested) {
  if (requested != 0) return requested;
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

void RequireThreads(int32_t requested, const std::string& field) {
  Require(requested >= 0 && requested <= kMaxShards, field, std::to_string(requested),
          "0 (two on two cores or more) to " + std::to_string(kMaxShards));
}

}  // namespace

int LearnerThreadsOf(const TrainConfig& c) { return ThreadsOf(c.learner_threads()); }

int DiscriminatorThreadsOf(const TrainConfig& c) { return ThreadsOf(c.discriminator_threads()); }

learner::LearnerConfig LearnerConfigOf(const TrainConfig& c) {
  learner::LearnerConfig l;
  l.gamma = c.gamma();
  l.learning_rate = c.learning_rate();
  l.value_coef = c.value_coef();
  l.entropy_coef = c.entropy_coef();
  l.huber_delta = c.huber_delta();
  l.trace_lambda = c.trace_lambda();
  l.rho_bar = c.rho_bar();
  l.c_bar = c.c_bar();
  l.value_clip = c.value_clip();
  l.grad_clip = c.grad_clip();
  l.normalize_advantages = !c.raw_advantages();
  l.epsilon = c.epsilon();
  l.success_rate_step = c.success_rate_step();
  l.learning_rate_end = c.learning_rate_end();
  l.learning_rate_decay_steps = c.learning_rate_decay_steps();
  l.entropy_coef_end = c.entropy_coef_end();
  l.entropy_decay_steps = c.entropy_decay_steps();
  l.env_reward_weight = c.env_reward_weight();
  l.imitation_weight = c.imitation_weight();
  l.compute_threads = LearnerThreadsOf(c);
  l.update_pieces = c.learner_pieces();
  l.unroll_length = c.unroll_length();
  learner::ValidateLearnerConfig(l);
  return l;
}

actor::ActorConfig ActorConfigOf(const TrainConfig& c, int actor_id) {
  actor::ActorConfig a;
  a.env = EnvConfigOf(c);
  a.num_envs = c.envs_per_actor();
  a.epsilon = c.epsilon();
  a.actor_id = actor_id;
  a.seed = c.seed();
  a.self_explore = c.self_explore();
  actor::ValidateActorConfig(a);
  return a;
}

discriminator::DiscriminatorConfig DiscriminatorConfigOf(const TrainConfig& c) {
  discriminator::DiscriminatorConfig d;
  try {
    d.method = discriminator::ParseImitationMethod(c.imitation_method());
    d.normalization = discriminator::ParseNormalization(c.normalize());
  } catch (const InputError& e) {
    throw InputError(std::string("train config: ") + e.what());
  }
  d.pairs.rtgd_min_gap = c.rtgd_min_gap();
  d.pairs.atd_pairs_per_step = c.atd_pairs_per_step();
  d.learning_rate = c.discriminator_learning_rate();
  d.hidden = c.discriminator_hidden();
  d.conv_layers =
      c.discriminator_conv_layers() == 0 ? c.conv_layers() : c.discriminator_conv_layers();
  d.encoder = c.env() == "doom-myway" ? model::Encoder::kPixels : model::Encoder::kResidual;
  d.precision = PrecisionOf(c);
  d.channels = c.discriminator_channels() == 0 ? c.channels() : c.discriminator_channels();
  d.train_episodes = c.discriminator_train_episodes();
  d.train_every = std::max(1, c.discriminator_train_every());
  d.compute_threads = DiscriminatorThreadsOf(c);
  d.norm_groups = c.norm_groups();
  d.seed = DeriveSeed(c.seed(), 77);
  discriminator::ValidateDiscriminatorConfig(d);
  return d;
}

void ValidateTrainConfig(const TrainConfig& c) {
  ParseRecipe(c.recipe());
  Require(c.env() != "doom-myway" || ParseRecipe(c.recipe()) == "rilo", "recipe", c.recipe(),
          "rilo for doom-myway (\"paper\" is the paper's grid settings; doom-myway's defaults "
          "are already the paper's ViZDoom D and Pathak et al.'s policy)");
  RequireThreads(c.learner_threads(), "learner_threads");
  Require(c.learner_pieces() >= 0 && c.learner_pieces() <= kMaxShards, "learner_pieces",
          std::to_string(c.learner_pieces()),
          "0 (one per learner thread) to " + std::to_string(kMaxShards));
  RequireThreads(c.discriminator_threads(), "discriminator_threads");
  EnvConfigOf(c);
  NetworkConfigOf(c);
  LearnerConfigOf(c);
  ActorConfigOf(c, 0);
  Require(c.discriminator_train_every() >= 0 &&
              c.discriminator_train_every() <= discriminator::kMaxTrainEvery,
          "discriminator_train_every", std::to_string(c.discriminator_train_every()),
          "0 or 1 (every batch, the paper's) to " + std::to_string(discriminator::kMaxTrainEvery));
  DiscriminatorConfigOf(c);
  Require(c.discriminator_batch() >= 1 && c.discriminator_batch() <= 4096, "discriminator_batch",
          std::to_string(c.discriminator_batch()), "1 to 4096");
  Require(c.discriminator_train_episodes() >= 0 &&
              c.discriminator_train_episodes() <= c.discriminator_batch(),
          "discriminator_train_episodes", std::to_string(c.discriminator_train_episodes()),
          "0 (every scored episode) to discriminator_batch (" +
              std::to_string(c.discriminator_batch()) + ")");
  Require(c.discriminator_scorers() >= 0 && c.discriminator_scorers() <= kMaxScorers,
          "discriminator_scorers", std::to_string(c.discriminator_scorers()),
          "0 (the discriminator scores) to " + std::to_string(kMaxScorers));
  Require(c.discriminator_scorers() == 0 || !c.demos().empty(), "discriminator_scorers",
          std::to_string(c.discriminator_scorers()), "0 without demos (nothing to score)");
  Require(!c.self_explore() || !c.demos().empty(), "self_explore", "true",
          "only with demos (self-exploration switches the imitation reward on and off)");
  Require(c.env_reward_weight() > 0 || !c.demos().empty(), "env_reward_weight",
          std::to_string(c.env_reward_weight()), "> 0 without demos (nothing to learn from)");
  Require(c.actors() >= 1 && c.actors() <= 64, "actors", std::to_string(c.actors()), "1 to 64");
  Require(c.batch_episodes() >= 1 && c.batch_episodes() <= 100000, "batch_episodes",
          std::to_string(c.batch_episodes()), "1 to 100000");
  Require(c.max_policy_lag() >= 0, "max_policy_lag", std::to_string(c.max_policy_lag()), ">= 0");
  Require(c.env_steps() >= 1, "env_steps", std::to_string(c.env_steps()), ">= 1");
  // The budget is checked after each update, and an episode has at least one step: a batch of
  // more episodes than the budget has steps would overshoot it before the first check.
  Require(static_cast<uint64_t>(c.batch_episodes()) <= c.env_steps(), "batch_episodes",
          std::to_string(c.batch_episodes()) + " with env_steps = " + std::to_string(c.env_steps()),
          "at most env_steps episodes per update (each episode has at least one step)");
  Require(c.checkpoint_every() >= 1, "checkpoint_every", std::to_string(c.checkpoint_every()),
          ">= 1");
  Require(c.keep_checkpoints() >= 1 && c.keep_checkpoints() <= 1000, "keep_checkpoints",
          std::to_string(c.keep_checkpoints()), "1 to 1000");
  std::set<std::string> recorded;
  for (const std::string& stream : c.record()) {
    Require(stream == kRecordLearnerTrajectories || stream == kRecordScoredTrajectories, "record",
            "\"" + stream + "\"",
            std::string(kRecordLearnerTrajectories) + " or " + kRecordScoredTrajectories);
    Require(recorded.insert(stream).second, "record", "\"" + stream + "\" twice",
            "each stream once");
    Require(stream != kRecordScoredTrajectories || !c.demos().empty(), "record",
            "\"" + stream + "\" without demos",
            "scored_trajectories only when the run imitates (no discriminator scores otherwise)");
  }
  Require(c.record_file_mib() >= 1 && c.record_file_mib() <= 65536, "record_file_mib",
          std::to_string(c.record_file_mib()), "1 to 65536");
}

}  // namespace rilo::runner
