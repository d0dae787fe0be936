# rilo_discriminator: the discriminator role (between actors and learner): imitation-reward
# arithmetic (pairs, scores, normalization; no LibTorch), the discriminator network, and the
# scoring and training core the service runs.
rilo_library(rilo_discriminator
  SRCS discriminator.cc discriminator_config.cc discriminator_network.cc discriminator_service.cc imitation_reward.cc scorer_service.cc
  DEPS rilo_model rilo_transport rilo_trajectory_log rilo_env rilo_common rilo_proto)

rilo_test(discriminator_test
  SRCS discriminator_test.cc discriminator_network_test.cc imitation_reward_test.cc
  DEPS rilo_discriminator rilo_expert)
