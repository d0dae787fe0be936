// Validators for integer flags, checked on the text before CLI11 converts it: digits only
// (and a leading '-' where negatives are accepted), no wrap-around into an unsigned type, and
// a bound. The message names the value and what is accepted.
// Thread safety: the validators are values; use them from main's thread.
#ifndef RILO_CLI_NUMBER_FLAGS_H_
#define RILO_CLI_NUMBER_FLAGS_H_

#include <CLI/CLI.hpp>

#include <cstdint>

namespace rilo::cli {

CLI::Validator IntegerIn(int64_t lo, int64_t hi);
CLI::Validator UnsignedIn(uint64_t lo, uint64_t hi);

}  // namespace rilo::cli

#endif  // RILO_CLI_NUMBER_FLAGS_H_
