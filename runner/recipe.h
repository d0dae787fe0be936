// Training recipes: named sets of TrainConfig values laid over the defaults before a config
// file and the flags, which override them. "rilo" is the defaults themselves, tuned here
// (docs/learning.md); "paper" is what the paper states for its grid worlds, with rilo's
// defaults only where it is silent (docs/results.md lists those). Thread safety: constant
// tables and pure functions.
#ifndef RILO_RUNNER_RECIPE_H_
#define RILO_RUNNER_RECIPE_H_

#include <string>
#include <string_view>
#include <vector>

#include "rilo/train_config.pb.h"

namespace rilo::runner {

// One value a recipe sets: a TrainConfig field in text format ("learning_rate: 0.0001") and
// the paper's words or the reason behind it.
struct RecipeSetting {
  std::string field;
  std::string value;
  std::string source;
};

// "rilo", "paper".
const std::vector<std::string>& RecipeNames();
// The recipe a stored config names: "" (written before recipes existed) is "rilo". Throws
// InputError naming the value and the accepted names.
std::string_view ParseRecipe(std::string_view name);
// The values the recipe sets, in the order applied; none for "rilo".
const std::vector<RecipeSetting>& RecipeSettings(std::string_view recipe);
// Sets the recipe's values and its name in `config`.
void ApplyRecipe(std::string_view recipe, TrainConfig* config);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_RECIPE_H_
