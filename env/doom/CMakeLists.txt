# rilo_doom_env: the doom-myway environment (the "my way home" level, its physics, a renderer,
# the distance field). Like rilo_env it needs no torch, zmq or protobuf; Eigen for geometry.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The level's tables are compiled in, so no binary needs a data path.
set(RILO_DOOM_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(table walls portals things sectors textures)
  string(TOUPPER ${table} name)
  file(READ ${RILO_DOOM_DATA}/${table}.csv RILO_${name}_CSV)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RILO_DOOM_DATA}/${table}.csv)
endforeach()
configure_file(${RILO_DOOM_DATA}/level_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/level_data.cc @ONLY)

rilo_library(rilo_doom_env
  SRCS distance_field.cc doom_config.cc doom_observation.cc doom_world.cc geodesic_agent.cc level.cc picture.cc player.cc renderer.cc
       ${CMAKE_CURRENT_BINARY_DIR}/level_data.cc
  DEPS rilo_env rilo_common Eigen3::Eigen)

rilo_test(doom_env_test
  SRCS distance_field_test.cc doom_observation_test.cc doom_world_test.cc level_test.cc player_test.cc renderer_test.cc
  DEPS rilo_doom_env)
# The renderer's fill loop vectorizes at -O3 only (renderer.cc, Renderer::Fill).
set_source_files_properties(renderer.cc PROPERTIES COMPILE_OPTIONS "-O3")
