# rilo_expert: experts that produce state-only demonstrations.
rilo_library(rilo_expert
  SRCS demo_recorder.cc
  DEPS rilo_env rilo_doom_env rilo_trajectory_log)

# Demos from trained policies need LibTorch (through the actor), so they are a target of
# their own: the fuzz build (clang) has no LibTorch.
if(TARGET rilo_actor)
  rilo_library(rilo_policy_demos
    SRCS policy_demos.cc
    DEPS rilo_expert rilo_actor rilo_model)
endif()

rilo_test(expert_test
  SRCS demo_recorder_test.cc
  DEPS rilo_expert)
