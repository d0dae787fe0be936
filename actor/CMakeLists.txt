# rilo_actor: batched environments and inference; emits finished episodes.
rilo_library(rilo_actor
  SRCS actor.cc actor_service.cc evaluation.cc evaluated_paths.cc
  DEPS rilo_env rilo_model rilo_trajectory_log rilo_transport)

rilo_test(actor_test
  SRCS actor_test.cc
  DEPS rilo_actor)
