# Cross-cutting tests: the environment conformance suite, allocation checks, and end-to-end
# tests of the `rilo` command with an independent log reader.
rilo_test(env_conformance_test SRCS env_conformance_test.cc DEPS rilo_env rilo_doom_env)
rilo_test(env_no_alloc_test SRCS env_no_alloc_test.cc DEPS rilo_env)

# The independent reader needs Debian's python3 with python3-protobuf (installed by
# deploy/install_deps.sh), whatever python3 comes first on PATH.
find_program(RILO_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rilo>
                 ${PROJECT_SOURCE_DIR}/proto ${RILO_SYSTEM_PYTHON})
set_tests_properties(cli_test PROPERTIES TIMEOUT 600)
rilo_sanitizer_environment(cli_test)
add_test(NAME train_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_cli_test.sh $<TARGET_FILE:rilo>
                 ${PROJECT_SOURCE_DIR}/proto ${RILO_SYSTEM_PYTHON})
set_tests_properties(train_cli_test PROPERTIES TIMEOUT 600)
rilo_sanitizer_environment(train_cli_test)

# The roles as processes over ipc:// (rilo learner / discriminator / actor).
add_test(NAME role_processes_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/role_processes_test.sh $<TARGET_FILE:rilo>)
set_tests_properties(role_processes_test PROPERTIES TIMEOUT 600)
rilo_sanitizer_environment(role_processes_test)

# deploy/launch.sh: a job of processes, actor kills, Ctrl-C and resume.
add_test(NAME launch_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.sh $<TARGET_FILE:rilo>)
set_tests_properties(launch_test PROPERTIES TIMEOUT 900)
rilo_sanitizer_environment(launch_test)

# Recorded streams (--record) and rilo replay into a job of role processes.
add_test(NAME replay_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh $<TARGET_FILE:rilo>)
set_tests_properties(replay_test PROPERTIES TIMEOUT 600)
rilo_sanitizer_environment(replay_test)

# A job secured with CURVE (rilo keys, deployment.curve_keys) over tcp loopback.
add_test(NAME secured_job_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secured_job_test.sh $<TARGET_FILE:rilo>)
set_tests_properties(secured_job_test PROPERTIES TIMEOUT 600)
rilo_sanitizer_environment(secured_job_test)

# The cluster path: deploy/slurm/rilo.sbatch and studies/comparison.sh --slurm on a
# single-node SLURM cluster the test starts (skipped, exit 77, where SLURM cannot start). These
# two test the scripts and the network set-up, so they run once, in the plain build.
if(NOT RILO_SANITIZE)
  # The study scripts (studies/) at a toy size: experts, a comparison with a trained expert,
  # the figures.
  add_test(NAME studies_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/studies_test.sh $<TARGET_FILE:rilo>)
  set_tests_properties(studies_test PROPERTIES TIMEOUT 600)
  add_test(NAME slurm_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:rilo>)
  set_tests_properties(slurm_test PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  # Three hosts as network namespaces joined by a bridge: learner and discriminator in one,
  # actors in the others, over tcp with CURVE (skipped, exit 77, without namespaces).
  add_test(NAME multihost_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh $<TARGET_FILE:rilo>)
  set_tests_properties(multihost_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# A hostile peer for the fault tests: bad input of every kind at a trajectory endpoint.
if(RILO_BUILD_TESTS)
  add_executable(flood_peer flood_peer.cc)
  target_link_libraries(flood_peer PRIVATE rilo_transport rilo_proto)
  rilo_target_settings(flood_peer)
endif()

# Faults a job of processes survives: floods of bad input, a stopped discriminator, learner
# kills while it checkpoints.
add_test(NAME fault_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh $<TARGET_FILE:rilo>
                                 $<TARGET_FILE:flood_peer>)
set_tests_properties(fault_test PROPERTIES TIMEOUT 600)
rilo_sanitizer_environment(fault_test)

# Actor and learner wired directly: a seeded A2C run on a small task must learn.
rilo_test(a2c_learning_test SRCS a2c_learning_test.cc DEPS rilo_actor rilo_learner TIMEOUT 600)

# The learner's rebuilt states and LSTM unroll against what the actor saw and acted with.
rilo_test(learner_rebuild_test SRCS learner_rebuild_test.cc DEPS rilo_actor rilo_learner)

# Learner and actors over inproc and tcp in one process.
rilo_test(pipeline_test SRCS pipeline_test.cc DEPS rilo_runner TIMEOUT 600)

# Actors, the discriminator service and the learner over inproc and tcp in one process.
rilo_test(three_role_pipeline_test SRCS three_role_pipeline_test.cc
          DEPS rilo_runner rilo_expert TIMEOUT 600)

# The discriminator training D while scorers score, and a scorer alone against bad input.
rilo_test(scorer_pipeline_test SRCS scorer_pipeline_test.cc DEPS rilo_runner TIMEOUT 300)

# Training runs as a user drives them: resumes, the run folder's rules.
rilo_test(training_run_test SRCS training_run_test.cc DEPS rilo_runner TIMEOUT 600)
