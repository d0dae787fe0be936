# rilo_trajectory_log: LogRecord files (headers + trajectories) over the record framing, and
# the rotating logs the roles record their streams to.
rilo_library(rilo_trajectory_log
  SRCS trajectory_log.cc rotating_log.cc state_record.cc
  DEPS rilo_common rilo_env rilo_env_settings rilo_proto)

rilo_test(trajectory_log_test
  SRCS trajectory_log_test.cc rotating_log_test.cc state_record_test.cc
  DEPS rilo_trajectory_log)
