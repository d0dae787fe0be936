# rilo_env: the grid worlds and their planner. Depends on nothing heavy: no torch, zmq or
# protobuf (zlib only for pictures, through rilo_common).
rilo_library(rilo_env
  SRCS environment.cc grid_config.cc grid_map.cc grid_observation.cc grid_observation_codec.cc grid_world.cc map_generator.cc
       move_style.cc
       planner.cc render.cc
  DEPS rilo_common)

rilo_test(env_test
  SRCS grid_observation_test.cc grid_world_test.cc map_generator_test.cc move_style_test.cc planner_test.cc
  DEPS rilo_env)

# planner.cc passes 32-byte board vectors between functions of internal linkage only; GCC's
# note that their ABI differs under AVX concerns no call across files, and for some template
# instances it comes without a source line, where the file's pragma cannot silence it.
set_source_files_properties(planner.cc PROPERTIES COMPILE_OPTIONS "-Wno-psabi")

add_subdirectory(doom)  # the doom-myway environment
add_subdirectory(registry)  # every environment behind one config type
