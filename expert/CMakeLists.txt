# rilo_expert: experts that produce state-only demonstrations.
rilo_library(rilo_expert
  SRCS demo_recorder.cc
  DEPS rilo_env rilo_trajectory_log)

rilo_test(expert_test
  SRCS demo_recorder_test.cc
  DEPS rilo_expert)
