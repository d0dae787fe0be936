# The `rilo` command: flag parsing and wiring only; the work lives in the libraries.
add_executable(rilo main.cc grid_flags.cc number_flags.cc env_command.cc demos_command.cc log_command.cc
                    train_command.cc eval_command.cc reward_command.cc
                    config_flags.cc role_commands.cc replay_command.cc run_summary.cc
                    status_command.cc keys_command.cc)
target_include_directories(rilo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rilo PRIVATE rilo_runner rilo_replay rilo_discriminator rilo_actor rilo_learner rilo_policy_demos rilo_expert rilo_trajectory_log
                      rilo_doom_env rilo_env rilo_common CLI11::CLI11)
rilo_target_settings(rilo)
target_compile_definitions(rilo PRIVATE RILO_VERSION="${PROJECT_VERSION}"
                                        RILO_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
