// Test-only: paths for scratch files, unique per process so parallel ctest runs never share.
#ifndef RILO_TESTS_TESTING_TEMP_PATH_H_
#define RILO_TESTS_TESTING_TEMP_PATH_H_

#include <unistd.h>

#include <filesystem>
#include <string>

namespace rilo::testing {

// <tmp>/rilo_test_<pid>_<name>; the caller removes the file.
inline std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("rilo_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

}  // namespace rilo::testing

#endif  // RILO_TESTS_TESTING_TEMP_PATH_H_
