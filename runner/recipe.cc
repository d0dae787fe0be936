#include "runner/recipe.h"

#include <stdexcept>

#include <google/protobuf/text_format.h>

#include "common/error.h"

namespace rilo::runner {
namespace {

// The paper's Method section and its appendices on the grid worlds (Environments Details,
// Implementation Details); every value here is stated there.
const std::vector<RecipeSetting>& PaperSettings() {
  static const std::vector<RecipeSetting> settings{
      {"learning_rate", "0.0001",
       "\"All weights are optimized using Adam with a learning rate of 1e-4\""},
      {"learning_rate_end", "0.0001", "the same rate throughout: no schedule is stated"},
      {"learning_rate_decay_steps", "0", "(constant)"},
      {"discriminator_learning_rate", "0.0001", "the same Adam rate for D"},
      {"gamma", "0.9", "\"we use discount factor gamma = 0.9\""},
      {"epsilon", "0.05", "\"and exploration rate epsilon = 0.05\""},
      {"head", "\"auto\"", "fully connected on F map, LSTM on P map"},
      {"input_encoding", "\"paper\"",
       "one matrix: 3 goal, 2 agent, -1 traps and walls, 0 otherwise (here divided by 3)"},
      {"discriminator_channels", "0",
       "the policy's width: \"a state encoder that has identical architectures\""},
      {"discriminator_hidden", "256", "\"2-layer MLP with 256 hidden units\""},
      {"normalize", "\"fixed\"", "\"We used fixed value of -log 0.5\""},
      {"imitation_weight", "1", "\"In all our experiment we always used lambda = 1\""},
  };
  return settings;
}

}  // namespace

const std::vector<std::string>& RecipeNames() {
  static const std::vector<std::string> names{"rilo", "paper"};
  return names;
}

std::string_view ParseRecipe(std::string_view name) {
  if (name.empty()) return "rilo";
  for (const std::string& known : RecipeNames()) {
    if (name == known) return known;
  }
  std::string accepted;
  for (const std::string& known : RecipeNames()) accepted += (accepted.empty() ? "" : ", ") + known;
  throw InputError("train config: recipe = \"" + std::string(name) +
                   "\" is invalid; accepted: " + accepted);
}

const std::vector<RecipeSetting>& RecipeSettings(std::string_view recipe) {
  static const std::vector<RecipeSetting> none;
  return ParseRecipe(recipe) == "paper" ? PaperSettings() : none;
}

void ApplyRecipe(std::string_view recipe, TrainConfig* config) {
  std::string text;
  for (const RecipeSetting& s : RecipeSettings(recipe)) text += s.field + ": " + s.value + "\n";
  if (!google::protobuf::TextFormat::MergeFromString(text, config)) {
    throw std::logic_error("recipe " + std::string(recipe) + " does not parse: " + text);
  }
  config->set_recipe(std::string(ParseRecipe(recipe)));
}

}  // namespace rilo::runner
