# rilo_learner: the A2C learner: reward assembly, value targets, advantages and V-trace, the
# loss.
rilo_library(rilo_learner
  SRCS a2c_loss.cc learner.cc learner_service.cc returns.cc reward_assembly.cc
  DEPS rilo_env rilo_model rilo_trajectory_log rilo_transport)

rilo_test(learner_test
  SRCS a2c_loss_test.cc learner_test.cc returns_test.cc reward_assembly_test.cc
  DEPS rilo_learner rilo_trajectory_log)
