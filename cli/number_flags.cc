#include "cli/number_flags.h"

#include <cerrno>
#include <cstdlib>
#include <string>

namespace rilo::cli {
namespace {

bool AllDigits(const std::string& s, size_t from) {
  if (s.size() <= from) return false;
  for (size_t i = from; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  return true;
}

std::string Range(const std::string& lo, const std::string& hi) { return lo + " to " + hi; }

}  // namespace

CLI::Validator IntegerIn(int64_t lo, int64_t hi) {
  const std::string accepted = Range(std::to_string(lo), std::to_string(hi));
  return CLI::Validator(
      [lo, hi, accepted](std::string& text) -> std::string {
        if (!AllDigits(text, !text.empty() && text[0] == '-' ? 1 : 0)) {
          return text + " is not a whole number; accepted: " + accepted;
        }
        errno = 0;
        const long long v = std::strtoll(text.c_str(), nullptr, 10);
        if (errno == ERANGE || v < lo || v > hi) {
          return text + " is out of range; accepted: " + accepted;
        }
        return {};
      },
      "INT in [" + accepted + "]");
}

CLI::Validator UnsignedIn(uint64_t lo, uint64_t hi) {
  const std::string accepted = Range(std::to_string(lo), std::to_string(hi));
  return CLI::Validator(
      [lo, hi, accepted](std::string& text) -> std::string {
        if (!text.empty() && text[0] == '-' && AllDigits(text, 1)) {
          return text + " is negative; accepted: " + accepted;
        }
        if (!AllDigits(text, 0)) return text + " is not a whole number; accepted: " + accepted;
        errno = 0;
        const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE || v < lo || v > hi) {
          return text + " is out of range; accepted: " + accepted;
        }
        return {};
      },
      "UINT in [" + accepted + "]");
}

}  // namespace rilo::cli
