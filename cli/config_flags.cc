#include "cli/config_flags.h"

#include <csignal>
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
#include "runner/recipe.h"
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

namespace pb = google::protobuf;

// The message a flag's field lives in: the TrainConfig itself or one of its sections
// (deployment), reached from the config for reading and for writing.
struct Section {
  std::function<const pb::Message&(const TrainConfig&)> read;
  std::function<pb::Message*(TrainConfig*)> write;
  std::string prefix;  // "" or "deployment."
};

// --NAME A,B for a repeated string field: when given (once, or again for more values), it
// replaces the file's list.
void AddListFlag(CLI::App* cmd, ConfigFlags* flags, const Section& section,
                 const pb::FieldDescriptor* field, const rilo::Flag& flag,
                 const std::string& help) {
  if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_STRING) {
    throw std::logic_error("TrainConfig." + section.prefix + field->name() +
                           ": no flag for a list of its type");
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
  flags->overrides.push_back([option, values, field, write = section.write](TrainConfig* c) {
    if (option->count() == 0) return;
    pb::Message* m = write(c);
    const pb::Reflection* reflection = m->GetReflection();
    reflection->ClearField(m, field);
    for (const std::string& value : *values) reflection->AddString(m, field, value);
  });
}

// One flag per field of `section` that carries the (flag) option, in the proto's order, with
// the proto's name, help and accepted values: the proto is the one table of flags. A
// message field without the option is a section whose own fields may carry it.
void AddFieldFlags(CLI::App* cmd, ConfigFlags* flags, const Section& section,
                   const pb::Descriptor* descriptor) {
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const pb::FieldDescriptor* field = descriptor->field(i);
    if (!field->options().HasExtension(rilo::flag)) {
      if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && !field->is_repeated()) {
        const Section inner{
            [read = section.read, field](const TrainConfig& c) -> const pb::Message& {
              const pb::Message& m = read(c);
              return m.GetReflection()->GetMessage(m, field);
            },
            [write = section.write, field](TrainConfig* c) {
              pb::Message* m = write(c);
              return m->GetReflection()->MutableMessage(m, field);
            },
            section.prefix + field->name() + "."};
        AddFieldFlags(cmd, flags, inner, field->message_type());
      }
      continue;
    }
    const rilo::Flag& flag = field->options().GetExtension(rilo::flag);
    const std::string help = flag.help() + " [" + section.prefix + field->name() + "]";
    if (field->is_repeated()) {
      AddListFlag(cmd, flags, section, field, flag, help);
      continue;
    }
    const auto& read = section.read;
    const auto& write = section.write;
    // One reflection serves every message of the section's type.
    const pb::Reflection* reflection = read(DefaultTrainConfigCached()).GetReflection();
    switch (field->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT32:
        AddValueFlag<int32_t>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetInt32(read(c), field); },
            [=](TrainConfig* c, int32_t v) { reflection->SetInt32(write(c), field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64:
        AddValueFlag<int64_t>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetInt64(read(c), field); },
            [=](TrainConfig* c, int64_t v) { reflection->SetInt64(write(c), field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        AddValueFlag<uint64_t>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetUInt64(read(c), field); },
            [=](TrainConfig* c, uint64_t v) { reflection->SetUInt64(write(c), field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        AddValueFlag<double>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetDouble(read(c), field); },
            [=](TrainConfig* c, double v) { reflection->SetDouble(write(c), field, v); });
        break;
      case pb::FieldDescriptor::CPPTYPE_STRING: {
        CLI::Option* option = AddValueFlag<std::string>(
            cmd, flags, flag.name(), help,
            [=](const TrainConfig& c) { return reflection->GetString(read(c), field); },
            [=](TrainConfig* c, const std::string& v) {
              reflection->SetString(write(c), field, v);
            });
        if (flag.accepted_size() > 0) {
          option->check(CLI::IsMember(
              std::vector<std::string>(flag.accepted().begin(), flag.accepted().end())));
        }
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_BOOL: {
        // A switch: present sets the field true.
        CLI::Option* option = cmd->add_flag("--" + flag.name(), help);
        flags->overrides.push_back([option, reflection, field, write](TrainConfig* c) {
          if (option->count() > 0) reflection->SetBool(write(c), field, true);
        });
        break;
      }
      default:
        // Every rilo command fails at its start then, so cli_test.sh catches it.
        throw std::logic_error("TrainConfig." + section.prefix + field->name() +
                               ": no flag for its type");
    }
  }
}

}  // namespace

void AddConfigFlags(CLI::App* cmd, ConfigFlags* flags) {
  cmd->add_option("--config", flags->config_file, "TrainConfig in protobuf text format")
      ->check(CLI::ExistingFile);
  std::string paper;
  for (const runner::RecipeSetting& s : runner::RecipeSettings("paper")) {
    paper += (paper.empty() ? "" : ", ") + s.field + " " + s.value;
  }
  cmd->add_option("--recipe", flags->recipe,
                  "rilo (the defaults, tuned here) or paper (what the paper states: " + paper +
                      "; the rest as rilo). --config values and flags override it [recipe]")
      ->check(CLI::IsMember(runner::RecipeNames()));
  const Section config{[](const TrainConfig& c) -> const pb::Message& { return c; },
                       [](TrainConfig* c) -> pb::Message* { return c; }, ""};
  AddFieldFlags(cmd, flags, config, TrainConfig::descriptor());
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
    // A run keeps its recipe: naming another is refused below as a change of the field.
    if (!flags.recipe.empty() && flags.recipe != runner::ParseRecipe(config.recipe())) {
      config.set_recipe(flags.recipe);
    }
  } else {
    std::string recipe = flags.recipe;
    if (recipe.empty() && !flags.config_file.empty()) {
      TrainConfig file;
      runner::MergeTrainConfigFile(flags.config_file, &file);
      recipe = file.recipe();
    }
    // The defaults, the recipe, the file, the flags, in that order over each other.
    auto layered = [&](TrainConfig defaults) {
      if (!recipe.empty()) runner::ApplyRecipe(recipe, &defaults);
      if (!flags.config_file.empty()) {
        runner::MergeTrainConfigFile(flags.config_file, &defaults);
        defaults.set_recipe(std::string(runner::ParseRecipe(recipe)));  // the file may name another
      }
      for (const auto& apply : flags.overrides) apply(&defaults);
      return defaults;
    };
    // The defaults are the environment's: the layers over the grids' say which it is.
    config = layered(runner::DefaultTrainConfig());
    if (config.env() == "doom-myway") {
      TrainConfig doom = runner::DefaultTrainConfig();
      runner::SetDoomDefaults(&doom);
      config = layered(doom);
    }
  }
  if (!resume.empty()) {
    for (const auto& apply : flags.overrides) apply(&config);
  }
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
