# rilo_bench: Google Benchmark binary; items_per_second counts steps, maps or records;
# BM_EndToEnd and BM_EndToEndImitation report the embedded pipelines against the tight loops,
# BM_Discriminator the discriminator role against the learner it feeds, as counters.
add_executable(rilo_bench cpu_bench.cc discriminator_bench.cc doom_bench.cc doom_learning_bench.cc env_bench.cc log_bench.cc messaging_bench.cc
               model_bench.cc pipeline_bench.cc
               harness.cc)
target_include_directories(rilo_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rilo_bench PRIVATE rilo_runner rilo_discriminator rilo_model rilo_expert rilo_doom_env rilo_env rilo_common benchmark::benchmark
                      benchmark::benchmark_main)
rilo_target_settings(rilo_bench)

# Smoke test: the benchmarks run and report (figures come from running rilo_bench itself).
if(RILO_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND rilo_bench --benchmark_min_time=0.001
           "--benchmark_filter=grid-f/knight|BM_ObservationEncoding|BM_DoomRender|BM_ReadFramingOnly|BM_Discriminator/csd_ssd_rtgd_atd:3/channels:8/train_episodes:0|BM_LearnerUpdate/threads:2/pieces:4")
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120)
  rilo_sanitizer_environment(bench_smoke)
endif()

# rilo_op_profile: a training step's time per LibTorch op (see its --help).
add_executable(rilo_op_profile op_profile.cc)
target_include_directories(rilo_op_profile PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rilo_op_profile PRIVATE rilo_runner rilo_model rilo_common)
rilo_target_settings(rilo_op_profile)
