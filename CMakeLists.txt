# rilo: reinforced imitation learning from state-only observations across action spaces.
# The folders are added in the order data flows through the system (see README.md).
cmake_minimum_required(VERSION 3.25)
project(rilo VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RILO_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RILO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RILO_TSAN "Build the LibTorch-free libraries and their tests with ThreadSanitizer" OFF)
option(RILO_BUILD_TESTS "Build the unit and integration tests" ON)
option(RILO_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(RILO_CCACHE ccache)
if(RILO_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RILO_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${RILO_CCACHE})
endif()

include(cmake/rilo_helpers.cmake)

find_package(Protobuf REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
if(NOT RILO_FUZZ)
  find_package(cppzmq CONFIG REQUIRED)
endif()
if(NOT RILO_FUZZ AND NOT RILO_TSAN)
  find_package(Torch REQUIRED)
endif()
if(RILO_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(RILO_BUILD_TESTS OR RILO_FUZZ)
  enable_testing()
endif()
if(RILO_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()

if(RILO_FUZZ)
  # The fuzz build (clang) covers what reads outside input from files: the record framing and
  # the trajectory logs. clang 14 cannot parse the LibTorch headers against libstdc++ 12, so
  # nothing that needs LibTorch is configured here.
  add_subdirectory(proto)
  add_subdirectory(common)
  add_subdirectory(env)
  add_subdirectory(trajectory_log)
  add_subdirectory(expert)
  add_subdirectory(fuzz)
  return()
endif()

if(RILO_TSAN)
  # The ThreadSanitizer build covers the threads that need no LibTorch: the shard pool, the
  # role loggers and peer deadlines (common), the sockets and the CURVE authenticator thread
  # (transport), the log writers, and the replayer with its receipt thread. LibTorch itself is
  # not built with TSan, so its thread pool would only report on its own internals.
  add_subdirectory(proto)
  add_subdirectory(common)
  add_subdirectory(transport)
  add_subdirectory(env)
  add_subdirectory(trajectory_log)
  add_subdirectory(expert)
  add_subdirectory(replay)
  return()
endif()

add_subdirectory(proto)           # wire formats and log schema
add_subdirectory(common)          # checks, RNG, CRC32C, record framing, files, progress
add_subdirectory(transport)       # ZeroMQ sockets with deadlines and caps
add_subdirectory(env)             # grid worlds and the shortest-path planner
add_subdirectory(trajectory_log)  # trajectory logs: LogRecord files in TFRecord framing
add_subdirectory(model)           # LibTorch networks shared by actors and the learner
add_subdirectory(actor)           # actors: batched environments and inference
add_subdirectory(expert)          # experts that record state-only demos
add_subdirectory(discriminator_service)  # imitation rewards: pairs, scores, the discriminator
add_subdirectory(learner)         # A2C learner
add_subdirectory(replay)          # recorded trajectory logs streamed into a running job
add_subdirectory(runner)          # wiring: a training run of learner + actors in one process
add_subdirectory(cli)             # the `rilo` command
if(RILO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(RILO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
