#include "runner/recipe.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace {

TEST(RecipeTest, ThePaperRecipeSetsWhatThePaperStates) {
  TrainConfig c = DefaultTrainConfig();
  c.set_env("grid-p");
  ApplyRecipe("paper", &c);
  EXPECT_EQ(c.recipe(), "paper");
  const learner::LearnerConfig l = LearnerConfigOf(c);
  EXPECT_DOUBLE_EQ(l.learning_rate, 1e-4);
  EXPECT_DOUBLE_EQ(l.learning_rate_end, 1e-4);  // constant: no schedule is stated
  EXPECT_DOUBLE_EQ(l.gamma, 0.9);
  EXPECT_DOUBLE_EQ(l.epsilon, 0.05);
  EXPECT_DOUBLE_EQ(l.imitation_weight, 1.0);
  EXPECT_EQ(NetworkConfigOf(c).input, model::InputEncoding::kPaper);
  EXPECT_EQ(NetworkConfigOf(c).head, model::HeadKind::kLstm);  // grid-p
  c.set_env("grid-f");
  EXPECT_EQ(NetworkConfigOf(c).head, model::HeadKind::kFeedForward);
  c.set_demos("demos.tfrecord");
  const discriminator::DiscriminatorConfig d = DiscriminatorConfigOf(c);
  EXPECT_DOUBLE_EQ(d.learning_rate, 1e-4);
  EXPECT_EQ(d.hidden, 256);
  EXPECT_EQ(d.normalization, discriminator::Normalization::kFixed);
  // D's encoder follows the policy's width, whatever it is.
  EXPECT_EQ(d.channels, c.channels());
  c.set_channels(12);
  EXPECT_EQ(DiscriminatorConfigOf(c).channels, 12);
  ValidateTrainConfig(c);
}

TEST(RecipeTest, TheRiloRecipeIsTheDefaults) {
  TrainConfig c = DefaultTrainConfig();
  ApplyRecipe("rilo", &c);
  EXPECT_EQ(c.SerializeAsString(), DefaultTrainConfig().SerializeAsString());
  EXPECT_TRUE(RecipeSettings("rilo").empty());
  // The paper's recipe changes the fields it lists and no other.
  TrainConfig paper = DefaultTrainConfig();
  ApplyRecipe("paper", &paper);
  for (const RecipeSetting& s : RecipeSettings("paper")) {
    const auto* field = TrainConfig::descriptor()->FindFieldByName(s.field);
    ASSERT_NE(field, nullptr) << s.field;
    EXPECT_FALSE(s.source.empty()) << s.field;
    paper.GetReflection()->ClearField(&paper, field);
    c.GetReflection()->ClearField(&c, field);
  }
  paper.clear_recipe();
  c.clear_recipe();
  EXPECT_EQ(paper.SerializeAsString(), c.SerializeAsString());
}

TEST(RecipeTest, UnknownNamesAreRefusedNamingTheAcceptedOnes) {
  EXPECT_EQ(ParseRecipe(""), "rilo");  // a config from before recipes
  try {
    ParseRecipe("papr");
    FAIL() << "papr was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "train config: recipe = \"papr\" is invalid; accepted: rilo, paper");
  }
  TrainConfig c = DefaultTrainConfig();
  c.set_recipe("tuned");
  EXPECT_THROW(ValidateTrainConfig(c), InputError);
}

}  // namespace
}  // namespace rilo::runner
