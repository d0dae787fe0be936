#include "env/registry/env_settings.h"

#include <string>

namespace rilo::env {

DoomSettings DoomSettingsOf(const doom::DoomConfig& config) {
  DoomSettings s;
  s.set_spawn(std::string(doom::SpawnRuleName(config.spawn)));
  s.set_reward(std::string(RewardKindName(config.reward)));
  s.set_dense_scale(config.dense_scale);
  s.set_action_repeat(config.action_repeat);
  s.set_timeout_tics(config.timeout_tics);
  s.set_frame_width(config.frame_width);
  s.set_frame_height(config.frame_height);
  s.set_grey(config.grey);
  s.set_frame_stack(config.frame_stack);
  return s;
}

doom::DoomConfig DoomConfigOf(const DoomSettings& s, std::string_view actions) {
  doom::DoomConfig c;
  c.actions = doom::ParseActionSpace(actions);
  c.spawn = doom::ParseSpawnRule(s.spawn());
  c.reward = ParseRewardKind(s.reward());
  c.dense_scale = s.dense_scale();
  c.action_repeat = s.action_repeat();
  c.timeout_tics = s.timeout_tics();
  c.frame_width = s.frame_width();
  c.frame_height = s.frame_height();
  c.grey = s.grey();
  c.frame_stack = s.frame_stack();
  doom::ValidateDoomConfig(c);
  return c;
}

}  // namespace rilo::env
