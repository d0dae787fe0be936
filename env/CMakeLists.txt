# rilo_env: the grid worlds and their planner. Depends on nothing heavy: no torch, zmq or
# protobuf (zlib only for pictures, through rilo_common).
rilo_library(rilo_env
  SRCS environment.cc grid_config.cc grid_map.cc grid_observation.cc grid_world.cc map_generator.cc
       move_style.cc
       planner.cc render.cc
  DEPS rilo_common)

rilo_test(env_test
  SRCS grid_world_test.cc map_generator_test.cc move_style_test.cc planner_test.cc
  DEPS rilo_env)
