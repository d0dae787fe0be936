# rilo_runner: the wiring of the roles into a training run (config, threads, run folder).
# Binaries and integration tests use it; the roles never include it.
rilo_library(rilo_runner
  SRCS actor_fleet.cc checkpoint_files.cc deployment.cc discriminator_stage.cc learner_stage.cc
       role_threads.cc scorer_pool.cc
       heartbeat.cc metrics_writer.cc role_processes.cc run_folder.cc stream_recorder.cc
       recipe.cc
       train_config.cc
       training_run.cc
  DEPS rilo_actor rilo_discriminator rilo_learner rilo_model rilo_proto rilo_trajectory_log)

rilo_test(train_config_test SRCS recipe_test.cc train_config_test.cc DEPS rilo_runner)

rilo_test(heartbeat_test
  SRCS heartbeat_test.cc
  DEPS rilo_runner)
