# Target-scoped build settings shared by every rilo target.

set(RILO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Werror)

set(RILO_SANITIZER_FLAGS)
if(RILO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RILO_FUZZ needs clang (libFuzzer); configure with "
                        "CC=clang CXX=clang++, got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Coverage for the fuzzer in every library, with ASan + UBSan to turn bugs into crashes.
  set(RILO_SANITIZER_FLAGS -fsanitize=fuzzer-no-link,address,undefined
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
elseif(RILO_TSAN)
  set(RILO_SANITIZER_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
elseif(RILO_SANITIZE)
  set(RILO_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
endif()

# Applies our warnings (as errors) and sanitizer flags to one of our own targets.
function(rilo_target_settings target)
  target_compile_options(${target} PRIVATE ${RILO_WARNINGS} ${RILO_SANITIZER_FLAGS})
  target_link_options(${target} PRIVATE ${RILO_SANITIZER_FLAGS})
endfunction()

# rilo_library(NAME SRCS ... DEPS ...): one static library per folder, headers included as
# "folder/file.h" from the repository root.
function(rilo_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SRCS})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  rilo_target_settings(${name})
endfunction()

# Sanitizer runtime settings for a test: our LeakSanitizer (ASan builds) or ThreadSanitizer
# (TSan builds) suppressions.
function(rilo_sanitizer_environment test)
  if(RILO_TSAN)
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT
                 "TSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/tsan.supp:second_deadlock_stack=1")
  endif()
  if(RILO_SANITIZE)
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT
                 "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
    # Half as long again under ASan: a rilo start takes about 3x as long (`rilo --version`:
    # 2.8 s against 0.9 s here), the shell tests start it many times, and every step is
    # slower. A hang still ends at the limit.
    get_test_property(${test} TIMEOUT timeout)
    if(timeout)
      math(EXPR timeout "${timeout} * 3 / 2")
      set_tests_properties(${test} PROPERTIES TIMEOUT ${timeout})
    endif()
  endif()
endfunction()

# rilo_test(NAME SRCS ... DEPS ... [LABELS ...]): a GoogleTest binary registered with ctest.
function(rilo_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SRCS;DEPS;LABELS" ${ARGN})
  if(NOT RILO_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  rilo_target_settings(${name})
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  rilo_sanitizer_environment(${name})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()
