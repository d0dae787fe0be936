// rilo train: loads the config (defaults, then --config FILE, then flags), and runs the
// learner and actors in one process (runner/training_run.h).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <google/protobuf/descriptor.h>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/error.h"
#include "rilo/train_config.pb.h"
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
  bool no_env_reward = false;  // sets TrainConfig.env_reward_weight to 0
  TrainConfig values;          // flag values, applied only where a flag was given
  std::vector<std::function<void(TrainConfig*)>> overrides;
};

// Registers --NAME for a value of type T read and written through `get` / `set`: when given,
// it overrides the file and the defaults.
template <typename T, typename Get, typename Set>
CLI::Option* AddValueFlag(CLI::App* cmd, TrainFlags* flags, const std::string& name,
                          const std::string& help, Get get, Set set) {
  auto value = std::make_shared<T>(get(DefaultTrainConfigCached()));
  CLI::Option* option = cmd->add_option("--" + name, *value, help)->capture_default_str();
  // The text is checked before CLI11 converts it: "-1" must not wrap into an unsigned field.
  if constexpr (std::is_same_v<T, uint64_t>) {
    option->check(UnsignedIn(0, UINT64_MAX));
  } else if constexpr (std::is_integral_v<T>) {
    option->check(IntegerIn(std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
  }
  flags->overrides.push_back([option, value, set](TrainConfig* c) {
    if (option->count() > 0) set(c, *value);
  });
  return option;
}

// One flag per TrainConfig field that carries the (flag) option, in the proto's order, with
// the proto's name, help and accepted values: the proto is the one table of flags.
void AddConfigFlags(CLI::App* cmd, TrainFlags* flags) {
  namespace pb = google::protobuf;
  const pb::Descriptor* descriptor = TrainConfig::descriptor();
  const pb::Reflection* reflection = TrainConfig::GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const pb::FieldDescriptor* field = descriptor->field(i);
    if (!field->options().HasExtension(rilo::flag)) continue;
    const rilo::Flag& flag = field->options().GetExtension(rilo::flag);
    const std::string help = flag.help() + " [" + field->name() + "]";
    switch (field->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT32:
        AddValueFlag<int32_t>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetInt32(c, field); },
            [=](TrainConfig* c, int32_t v) { reflection->SetInt32(c, field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64:
        AddValueFlag<int64_t>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetInt64(c, field); },
            [=](TrainConfig* c, int64_t v) { reflection->SetInt64(c, field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        AddValueFlag<uint64_t>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetUInt64(c, field); },
            [=](TrainConfig* c, uint64_t v) { reflection->SetUInt64(c, field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        AddValueFlag<double>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetDouble(c, field); },
            [=](TrainConfig* c, double v) { reflection->SetDouble(c, field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_STRING: {
        CLI::Option* option = AddValueFlag<std::string>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetString(c, field); },
            [=](TrainConfig* c, const std::string& v) { reflection->SetString(c, field, v); });
        if (flag.accepted_size() > 0) {
          option->check(CLI::IsMember(
              std::vector<std::string>(flag.accepted().begin(), flag.accepted().end())));
        }
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_BOOL: {
        // A switch: present sets the field true.
        CLI::Option* option = cmd->add_flag("--" + flag.name(), help);
        flags->overrides.push_back([option, reflection, field](TrainConfig* c) {
          if (option->count() > 0) reflection->SetBool(c, field, true);
        });
        break;
      }
      default:
        // Every rilo command fails at its start then, so cli_test.sh catches it.
        throw std::logic_error("TrainConfig." + field->name() + ": no flag for its type");
    }
  }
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
  AddConfigFlags(cmd, f.get());
  cmd->add_flag("--no-env-reward", f->no_env_reward,
                "pure imitation: learn from the imitation reward only");
  cmd->callback([f] { RunTrain(*f); });
}

}  // namespace rilo::cli
