#include "runner/train_config.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace rilo::runner {
namespace {

TrainConfig DoomDefaults() {
  TrainConfig c = DefaultTrainConfig();
  SetDoomDefaults(&c);
  return c;
}

// Expects ValidateTrainConfig to refuse `c` with a message naming `field`.
void ExpectRefused(const TrainConfig& c, const std::string& field) {
  try {
    ValidateTrainConfig(c);
    ADD_FAILURE() << "accepted a config with a bad " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(TrainConfigTest, DoomDefaultsArePathaksPolicyAndThePapersD) {
  TrainConfig c = DoomDefaults();
  c.set_demos("demos.tfrecord");  // imitating: the sparse reward under "auto"
  ValidateTrainConfig(c);
  const env::EnvConfig env = EnvConfigOf(c);
  const env::doom::DoomConfig* doom = env::DoomOf(env);
  ASSERT_NE(doom, nullptr);
  EXPECT_EQ(doom->spawn, env::doom::SpawnRule::kSparse);
  EXPECT_EQ(doom->actions, env::doom::ActionSpace::kSingle);
  EXPECT_EQ(doom->reward, env::RewardKind::kSparse);
  const model::PolicyNetworkConfig net = NetworkConfigOf(c);
  EXPECT_EQ(net.encoder, model::Encoder::kPixels);
  EXPECT_EQ(net.in_channels, 3);
  EXPECT_EQ(net.height, 42);
  EXPECT_EQ(net.conv_layers, 4);
  EXPECT_EQ(net.channels, 32);
  EXPECT_EQ(net.head, model::HeadKind::kLstm);
  EXPECT_EQ(net.hidden, 256);
  EXPECT_EQ(net.num_features, 1);  // the tau bit alone
  EXPECT_EQ(net.num_actions, 4);
  const discriminator::DiscriminatorConfig d = DiscriminatorConfigOf(c);
  EXPECT_EQ(d.encoder, model::Encoder::kPixels);
  EXPECT_EQ(d.conv_layers, 3);
  EXPECT_EQ(d.hidden, 64);
  EXPECT_EQ(d.normalization, discriminator::Normalization::kDynamic);
  // Pathak et al.'s A3C training: 20-action rollouts, Adam 1e-4, gamma 0.99, raw
  // advantages, entropy 0.01, clip 40, value at half weight; value targets up to 50.
  const learner::LearnerConfig l = LearnerConfigOf(c);
  EXPECT_EQ(l.unroll_length, 20);
  EXPECT_EQ(l.gamma, 0.99);
  EXPECT_EQ(l.learning_rate, 1e-4);
  EXPECT_EQ(l.learning_rate_decay_steps, 0u);
  EXPECT_EQ(l.entropy_coef, 0.01);
  EXPECT_EQ(l.entropy_coef_end, 0.01);
  EXPECT_EQ(l.entropy_decay_steps, 0u);
  EXPECT_FALSE(l.normalize_advantages);
  EXPECT_EQ(l.grad_clip, 40.0);
  EXPECT_EQ(l.value_clip, 50.0);
  EXPECT_EQ(c.batch_episodes(), 4);
  EXPECT_EQ(c.envs_per_actor(), 4);
  const learner::LearnerConfig grids = LearnerConfigOf(DefaultTrainConfig());
  EXPECT_EQ(grids.unroll_length, 0);  // the grids' whole episodes
  EXPECT_TRUE(grids.normalize_advantages);
  // The dense reward's scale travels to the env (the expert's shaping).
  TrainConfig dense = DoomDefaults();
  dense.set_reward("dense");
  EXPECT_EQ(env::DoomOf(EnvConfigOf(dense))->dense_scale, 100.0);

  c.set_frame_stack(4);
  c.set_grey(true);
  EXPECT_EQ(NetworkConfigOf(c).in_channels, 4);
}

TEST(TrainConfigTest, GridsKeepTheirNetworks) {
  const TrainConfig c = DefaultTrainConfig();
  ValidateTrainConfig(c);
  ASSERT_NE(env::GridOf(EnvConfigOf(c)), nullptr);
  EXPECT_EQ(NetworkConfigOf(c).encoder, model::Encoder::kResidual);
  EXPECT_EQ(DiscriminatorConfigOf(c).encoder, model::Encoder::kResidual);
  EXPECT_EQ(DiscriminatorConfigOf(c).conv_layers, c.conv_layers());
}

TEST(TrainConfigTest, PotentialShapingDiscountsTheNextDistanceByGamma) {
  TrainConfig c = DefaultTrainConfig();
  c.set_reward("dense");
  EXPECT_EQ(c.shaping(), "distance");
  EXPECT_FLOAT_EQ(env::GridOf(EnvConfigOf(c))->dense.potential_discount, 1.0f);
  c.set_shaping("");  // a config written before the field: rilo's distance shaping
  EXPECT_FLOAT_EQ(env::GridOf(EnvConfigOf(c))->dense.potential_discount, 1.0f);
  c.set_shaping("potential");
  c.set_gamma(0.9);
  EXPECT_FLOAT_EQ(env::GridOf(EnvConfigOf(c))->dense.potential_discount, 0.9f);
  c.set_shaping("potent");
  ExpectRefused(c, "shaping");
  TrainConfig doom_with_shaping = DoomDefaults();
  doom_with_shaping.set_shaping("potential");
  ExpectRefused(doom_with_shaping, "shaping");
}

TEST(TrainConfigTest, SettingsOfTheOtherEnvironmentAreRefusedByName) {
  TrainConfig doom_with_size = DoomDefaults();
  doom_with_size.set_size(13);
  ExpectRefused(doom_with_size, "size");
  TrainConfig doom_with_rule = DoomDefaults();
  doom_with_rule.set_wall_rule("paper");
  ExpectRefused(doom_with_rule, "wall_rule");
  TrainConfig grid_with_spawn = DefaultTrainConfig();
  grid_with_spawn.set_spawn("dense");
  ExpectRefused(grid_with_spawn, "spawn");
  TrainConfig grid_with_stack = DefaultTrainConfig();
  grid_with_stack.set_frame_stack(4);
  ExpectRefused(grid_with_stack, "frame_stack");
  TrainConfig doom_moves = DoomDefaults();
  doom_moves.set_moves("4-way");
  ExpectRefused(doom_moves, "4-way");
  TrainConfig grid_moves = DefaultTrainConfig();
  grid_moves.set_moves("single");
  ExpectRefused(grid_moves, "single");
  TrainConfig paper = DoomDefaults();
  paper.set_recipe("paper");
  ExpectRefused(paper, "recipe");
  TrainConfig bad_frame = DoomDefaults();
  bad_frame.set_frame_size(2);
  ExpectRefused(bad_frame, "frame_size");
}

}  // namespace
}  // namespace rilo::runner
