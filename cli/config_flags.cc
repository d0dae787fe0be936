#include "cli/config_flags.h"

#include <csignal>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <google/protobuf/descriptor.h>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/error.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"

namespace rilo::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

// Registers --NAME for a value of type T read and written through `get` / `set`: when given,
// it overrides the file and the defaults.
template <typename T, typename Get, typename Set>
CLI::Option* AddValueFlag(CLI::App* cmd, ConfigFlags* flags, const std::string& name,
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

// --NAME A,B for a repeated string field: when given (once, or again for more values), it
// replaces the file's list.
void AddListFlag(CLI::App* cmd, ConfigFlags* flags, const google::protobuf::FieldDescriptor* field,
                 const rilo::Flag& flag, const std::string& help) {
  if (field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_STRING) {
    throw std::logic_error("TrainConfig." + field->name() + ": no flag for a list of its type");
  }
  auto values = std::make_shared<std::vector<std::string>>();
  CLI::Option* option = cmd->add_option("--" + flag.name(), *values, help)
                            ->delimiter(',')
                            ->expected(1)
                            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (flag.accepted_size() > 0) {
    option->check(
        CLI::IsMember(std::vector<std::string>(flag.accepted().begin(), flag.accepted().end())));
  }
  flags->overrides.push_back([option, values, field](TrainConfig* c) {
    if (option->count() == 0) return;
    const google::protobuf::Reflection* reflection = c->GetReflection();
    reflection->ClearField(c, field);
    for (const std::string& value : *values) reflection->AddString(c, field, value);
  });
}

// One flag per TrainConfig field that carries the (flag) option, in the proto's order, with
// the proto's name, help and accepted values: the proto is the one table of flags.
void AddFieldFlags(CLI::App* cmd, ConfigFlags* flags) {
  namespace pb = google::protobuf;
  const pb::Descriptor* descriptor = TrainConfig::descriptor();
  const pb::Reflection* reflection = TrainConfig::GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const pb::FieldDescriptor* field = descriptor->field(i);
    if (!field->options().HasExtension(rilo::flag)) continue;
    const rilo::Flag& flag = field->options().GetExtension(rilo::flag);
    const std::string help = flag.help() + " [" + field->name() + "]";
    if (field->is_repeated()) {
      AddListFlag(cmd, flags, field, flag, help);
      continue;
    }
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

}  // namespace

void AddConfigFlags(CLI::App* cmd, ConfigFlags* flags) {
  cmd->add_option("--config", flags->config_file, "TrainConfig in protobuf text format")
      ->check(CLI::ExistingFile);
  AddFieldFlags(cmd, flags);
  cmd->add_flag("--no-env-reward", flags->no_env_reward,
                "pure imitation: learn from the imitation reward only");
}

TrainConfig LoadConfig(const ConfigFlags& flags, const std::string& resume) {
  TrainConfig config;
  if (!resume.empty()) {
    if (!flags.config_file.empty()) {
      throw InputError("--resume uses the run's own config; drop --config");
    }
    config = runner::StoredTrainConfig(resume);
  } else {
    config = runner::DefaultTrainConfig();
    if (!flags.config_file.empty()) runner::MergeTrainConfigFile(flags.config_file, &config);
  }
  for (const auto& apply : flags.overrides) apply(&config);
  if (flags.no_env_reward) config.set_env_reward_weight(0.0);
  // What the run is may not change on resume; said before any other check of the values, so
  // that the message names the change rather than a consequence of it.
  if (!resume.empty()) runner::CheckResumeChanges(runner::StoredTrainConfig(resume), config);
  runner::ValidateTrainConfig(config);
  return config;
}

const std::atomic<bool>& StopOnSignals() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return g_stop;
}

}  // namespace rilo::cli
