# rilo_env_registry: every environment behind one config type, for the roles that act and
# learn without knowing which (actors, the learner, the discriminator). No torch, zmq or
# protobuf, like the environments themselves.
rilo_library(rilo_env_registry
  SRCS env_config.cc
  DEPS rilo_env rilo_doom_env)

# rilo_env_settings: the environments' settings in the wire formats (snapshots, log headers).
rilo_library(rilo_env_settings
  SRCS env_settings.cc
  DEPS rilo_env_registry rilo_proto)

rilo_test(env_registry_test
  SRCS env_config_test.cc
  DEPS rilo_env_registry)
