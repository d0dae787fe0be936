# rilo_discriminator: the discriminator service (between actors and learner): imitation-reward
# arithmetic (pairs, scores, normalization), the discriminator network, and the service.
rilo_library(rilo_discriminator
  SRCS imitation_reward.cc
  DEPS rilo_common)

rilo_test(discriminator_test
  SRCS imitation_reward_test.cc
  DEPS rilo_discriminator)
