# libFuzzer targets (configure with clang and -DRILO_FUZZ=ON; deploy/test.sh does). The test
# runs the fuzzer for RILO_FUZZ_SECONDS from a seed corpus of valid logs.
set(RILO_FUZZ_SECONDS 60 CACHE STRING "How long the fuzz test runs")

add_executable(make_fuzz_seeds make_fuzz_seeds.cc)
target_link_libraries(make_fuzz_seeds PRIVATE rilo_expert)
rilo_target_settings(make_fuzz_seeds)

add_executable(record_reader_fuzz record_reader_fuzz.cc)
target_link_libraries(record_reader_fuzz PRIVATE rilo_trajectory_log)
rilo_target_settings(record_reader_fuzz)
target_link_options(record_reader_fuzz PRIVATE -fsanitize=fuzzer)

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz_seeds COMMAND make_fuzz_seeds ${corpus})
set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_corpus)
add_test(NAME record_reader_fuzz
         COMMAND record_reader_fuzz -max_total_time=${RILO_FUZZ_SECONDS} -timeout=10
                 -rss_limit_mb=2048 -print_final_stats=1 ${corpus})
set_tests_properties(record_reader_fuzz PROPERTIES FIXTURES_REQUIRED fuzz_corpus
                     TIMEOUT 600)
