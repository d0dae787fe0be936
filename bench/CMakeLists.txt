# rilo_bench: Google Benchmark binary; items_per_second counts steps, maps or records.
add_executable(rilo_bench env_bench.cc log_bench.cc)
target_include_directories(rilo_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rilo_bench PRIVATE rilo_expert rilo_env rilo_common benchmark::benchmark
                      benchmark::benchmark_main)
rilo_target_settings(rilo_bench)
