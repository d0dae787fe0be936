// rilo train: loads the config (defaults, then --config FILE, then flags), and runs the
// learner and actors in one process (runner/training_run.h).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include <google/protobuf/descriptor.h>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/error.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"
#include "runner/training_run.h"

namespace rilo::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct TrainFlags {
  std::string config_file;
  std::string out;
  std::string resume;
  bool print_config = false;
  bool force = false;
  bool quiet = false;
  bool self_explore = false;   // sets TrainConfig.self_explore
  bool no_env_reward = false;  // sets TrainConfig.env_reward_weight to 0
  TrainConfig values;          // flag values, applied only where a flag was given
  std::vector<std::function<void(TrainConfig*)>> overrides;
};

// The name of the one TrainConfig field that `set` sets, found by setting it on an empty
// config: --help names the field each flag sets without a second table of names.
template <typename T, typename Setter>
std::string FieldOf(Setter set, T probe) {
  TrainConfig c;
  (c.*set)(probe);
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  c.GetReflection()->ListFields(c, &fields);
  return fields.size() == 1 ? fields[0]->name() : std::string("?");
}

// Registers --NAME bound to a TrainConfig field: when given, it overrides file and defaults.
template <typename T>
void Override(CLI::App* cmd, TrainFlags* flags, const std::string& name, const std::string& help,
              T (TrainConfig::*get)() const, void (TrainConfig::*set)(T)) {
  auto value = std::make_shared<T>((DefaultTrainConfigCached().*get)());
  CLI::Option* option =
      cmd->add_option("--" + name, *value, help + " [" + FieldOf<T>(set, T(1)) + "]")
          ->capture_default_str();
  // The text is checked before CLI11 converts it: "-1" must not wrap into an unsigned field.
  if constexpr (std::is_same_v<T, uint64_t>) {
    option->check(UnsignedIn(0, UINT64_MAX));
  } else if constexpr (std::is_integral_v<T>) {
    option->check(IntegerIn(std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
  }
  flags->overrides.push_back([option, value, set](TrainConfig* c) {
    if (option->count() > 0) (c->*set)(*value);
  });
}

void OverrideString(CLI::App* cmd, TrainFlags* flags, const std::string& name,
                    const std::string& help, const std::string& (TrainConfig::*get)() const,
                    void (TrainConfig::*set)(const std::string&),
                    const std::vector<std::string>& accepted) {
  auto value = std::make_shared<std::string>((DefaultTrainConfigCached().*get)());
  CLI::Option* option =
      cmd->add_option("--" + name, *value,
                      help + " [" + FieldOf<const std::string&>(set, std::string("x")) + "]")
          ->capture_default_str();
  if (!accepted.empty()) option->check(CLI::IsMember(accepted));
  flags->overrides.push_back([option, value, set](TrainConfig* c) {
    if (option->count() > 0) (c->*set)(*value);
  });
}

void RunTrain(const TrainFlags& f) {
  TrainConfig config;
  runner::TrainingRunOptions options;
  options.progress = !f.quiet;
  if (!f.resume.empty()) {
    if (!f.config_file.empty())
      throw InputError("--resume uses the run's own config; drop --config");
    config = runner::StoredTrainConfig(f.resume);
    options.out = f.resume;
    options.resume = true;
  } else {
    config = runner::DefaultTrainConfig();
    if (!f.config_file.empty()) runner::MergeTrainConfigFile(f.config_file, &config);
    options.out = f.out;
    options.overwrite = f.force;
  }
  for (const auto& apply : f.overrides) apply(&config);
  if (f.self_explore) config.set_self_explore(true);
  if (f.no_env_reward) config.set_env_reward_weight(0.0);
  // What the run is may not change on resume; said before any other check of the values, so
  // that the message names the change rather than a consequence of it.
  if (options.resume) runner::CheckResumeChanges(runner::StoredTrainConfig(f.resume), config);
  runner::ValidateTrainConfig(config);
  if (f.print_config) {
    std::fputs(runner::FormatTrainConfig(config).c_str(), stdout);
    return;
  }
  if (options.out.empty()) throw InputError("--out is required (the run folder), or --resume DIR");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const runner::TrainingSummary s = runner::RunTraining(config, options, g_stop);
  std::printf("%s after %llu env steps, %lld updates; v %.3f\n", s.stopped ? "stopped" : "done",
              static_cast<unsigned long long>(s.env_steps), static_cast<long long>(s.version),
              s.success_rate);
  std::printf(
      "messages: %llu received, %llu malformed, %llu rejected, %llu stale, %llu lost; "
      "%llu weight updates published\n",
      static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.malformed),
      static_cast<unsigned long long>(s.rejected), static_cast<unsigned long long>(s.stale),
      static_cast<unsigned long long>(s.lost), static_cast<unsigned long long>(s.published));
  if (s.discriminator) {
    std::printf(
        "discriminator: %llu episodes scored, %llu passed (tau = 0), %llu malformed, %llu "
        "rejected; %llu D updates\n",
        static_cast<unsigned long long>(s.scored), static_cast<unsigned long long>(s.passed),
        static_cast<unsigned long long>(s.discriminator_malformed),
        static_cast<unsigned long long>(s.discriminator_rejected),
        static_cast<unsigned long long>(s.discriminator_updates));
  }
  std::printf(
      "run folder %s: config.pbtxt, metrics.csv, events.out.tfevents.* (TensorBoard), "
      "checkpoints/, policy.pb\n",
      options.out.c_str());
  if (g_stop.load()) {
    throw Interrupted(
        "train stopped by a signal after its final checkpoint; continue with "
        "rilo train --resume " +
        options.out);
  }
}

}  // namespace

const TrainConfig& DefaultTrainConfigCached() {
  static const TrainConfig config = runner::DefaultTrainConfig();
  return config;
}

void AddTrainCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("train", "train a policy with A2C (learner + actors)");
  cmd->footer(
      "Each flag sets the config field named in [brackets] (proto/rilo/train_config.proto).");
  auto f = std::make_shared<TrainFlags>();
  cmd->add_option("--config", f->config_file, "TrainConfig in protobuf text format")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", f->out,
                  "run folder to create (config.pbtxt, metrics.csv, checkpoints, policy); "
                  "required unless --resume");
  cmd->add_option("--resume", f->resume,
                  "continue the run in this folder; flags may change only the config fields " +
                      runner::ResumableFieldList() + " (--steps sets env_steps)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--print-config", f->print_config, "print the effective config and exit");
  cmd->add_flag("--force", f->force, "start over in a folder that holds a run");
  cmd->add_flag("--quiet", f->quiet, "no progress line");
  OverrideString(cmd, f.get(), "env", "grid-f or grid-p", &TrainConfig::env, &TrainConfig::set_env,
                 {"grid-f", "grid-p"});
  OverrideString(cmd, f.get(), "moves", "the learner's move style", &TrainConfig::moves,
                 &TrainConfig::set_moves, {"4-way", "king", "knight", "16-way"});
  OverrideString(cmd, f.get(), "reward", "auto (dense alone, sparse with --demos), dense or sparse",
                 &TrainConfig::reward, &TrainConfig::set_reward, {"auto", "dense", "sparse"});
  OverrideString(cmd, f.get(), "head", "auto, ff or lstm", &TrainConfig::head,
                 &TrainConfig::set_head, {"auto", "ff", "lstm"});
  Override<int32_t>(cmd, f.get(), "size", "map side", &TrainConfig::size, &TrainConfig::set_size);
  Override<double>(cmd, f.get(), "trap-probability", "grid-f inner trap rate",
                   &TrainConfig::trap_probability, &TrainConfig::set_trap_probability);
  Override<uint64_t>(cmd, f.get(), "steps", "env-step budget", &TrainConfig::env_steps,
                     &TrainConfig::set_env_steps);
  Override<uint64_t>(cmd, f.get(), "seed", "random seed", &TrainConfig::seed,
                     &TrainConfig::set_seed);
  Override<int32_t>(cmd, f.get(), "actors", "actor threads", &TrainConfig::actors,
                    &TrainConfig::set_actors);
  OverrideString(cmd, f.get(), "precision", "encoder convolutions in fp32, bf16 or auto",
                 &TrainConfig::precision, &TrainConfig::set_precision, {"fp32", "bf16", "auto"});
  Override<int32_t>(cmd, f.get(), "learner-threads",
                    "threads of each update (0: two on two cores or more)",
                    &TrainConfig::learner_threads, &TrainConfig::set_learner_threads);
  Override<int32_t>(cmd, f.get(), "envs", "environments per actor", &TrainConfig::envs_per_actor,
                    &TrainConfig::set_envs_per_actor);
  Override<int32_t>(cmd, f.get(), "batch", "episodes per update", &TrainConfig::batch_episodes,
                    &TrainConfig::set_batch_episodes);
  Override<int32_t>(cmd, f.get(), "channels", "encoder channels", &TrainConfig::channels,
                    &TrainConfig::set_channels);
  Override<int32_t>(cmd, f.get(), "hidden", "head width", &TrainConfig::hidden,
                    &TrainConfig::set_hidden);
  Override<double>(cmd, f.get(), "lr", "Adam learning rate", &TrainConfig::learning_rate,
                   &TrainConfig::set_learning_rate);
  Override<double>(cmd, f.get(), "lr-end", "learning rate at the end of its decay",
                   &TrainConfig::learning_rate_end, &TrainConfig::set_learning_rate_end);
  Override<uint64_t>(cmd, f.get(), "lr-decay-steps", "env steps of the learning-rate decay",
                     &TrainConfig::learning_rate_decay_steps,
                     &TrainConfig::set_learning_rate_decay_steps);
  Override<double>(cmd, f.get(), "entropy", "entropy bonus", &TrainConfig::entropy_coef,
                   &TrainConfig::set_entropy_coef);
  Override<double>(cmd, f.get(), "entropy-end", "entropy bonus at the end of its decay",
                   &TrainConfig::entropy_coef_end, &TrainConfig::set_entropy_coef_end);
  Override<uint64_t>(cmd, f.get(), "entropy-decay-steps", "env steps of the entropy decay",
                     &TrainConfig::entropy_decay_steps, &TrainConfig::set_entropy_decay_steps);
  Override<double>(cmd, f.get(), "epsilon", "epsilon-greedy rate", &TrainConfig::epsilon,
                   &TrainConfig::set_epsilon);
  Override<int32_t>(cmd, f.get(), "checkpoint-every", "updates between checkpoints",
                    &TrainConfig::checkpoint_every, &TrainConfig::set_checkpoint_every);
  // Imitation (the discriminator stage): on when --demos is given.
  OverrideString(cmd, f.get(), "demos", "expert demo log (states only): imitate it",
                 &TrainConfig::demos, &TrainConfig::set_demos, {});
  OverrideString(cmd, f.get(), "method", "discriminator input: csd, ssd, rtgd or atd",
                 &TrainConfig::imitation_method, &TrainConfig::set_imitation_method,
                 {"csd", "ssd", "rtgd", "atd"});
  OverrideString(cmd, f.get(), "normalize", "imitation reward normalization",
                 &TrainConfig::normalize, &TrainConfig::set_normalize, {"fixed", "dynamic"});
  Override<double>(cmd, f.get(), "lambda", "weight of the imitation reward",
                   &TrainConfig::imitation_weight, &TrainConfig::set_imitation_weight);
  Override<int32_t>(cmd, f.get(), "rtgd-gap", "RTGD: minimum gap of rho(t)",
                    &TrainConfig::rtgd_min_gap, &TrainConfig::set_rtgd_min_gap);
  Override<int32_t>(cmd, f.get(), "atd-pairs", "ATD: random pairs per step (0: all)",
                    &TrainConfig::atd_pairs_per_step, &TrainConfig::set_atd_pairs_per_step);
  Override<double>(cmd, f.get(), "disc-lr", "discriminator Adam learning rate",
                   &TrainConfig::discriminator_learning_rate,
                   &TrainConfig::set_discriminator_learning_rate);
  Override<int32_t>(cmd, f.get(), "disc-batch", "episodes per discriminator step",
                    &TrainConfig::discriminator_batch, &TrainConfig::set_discriminator_batch);
  Override<int32_t>(cmd, f.get(), "disc-threads",
                    "threads of D's update (0: two on two cores or more)",
                    &TrainConfig::discriminator_threads, &TrainConfig::set_discriminator_threads);
  Override<int32_t>(cmd, f.get(), "disc-train-episodes",
                    "of those, episodes D trains on per step (0: all, the paper's)",
                    &TrainConfig::discriminator_train_episodes,
                    &TrainConfig::set_discriminator_train_episodes);
  Override<int32_t>(cmd, f.get(), "disc-channels", "discriminator encoder channels",
                    &TrainConfig::discriminator_channels, &TrainConfig::set_discriminator_channels);
  cmd->add_flag("--self-explore", f->self_explore,
                "self-exploration: tau ~ Bernoulli(1 - v) per episode");
  cmd->add_flag("--no-env-reward", f->no_env_reward,
                "pure imitation: learn from the imitation reward only");
  cmd->callback([f] { RunTrain(*f); });
}

}  // namespace rilo::cli
