// Invariant checks for the whole system. A failed check is a bug in rilo, not bad input: it
// prints the condition, the values and the place, then aborts. Bad input from outside (files,
// flags, the network) is reported with a typed error instead (common/error.h).
// Thread-safe: checks share no state.
#ifndef RILO_COMMON_CHECK_H_
#define RILO_COMMON_CHECK_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace rilo {

namespace internal {

// Collects the message of a failed check and aborts when destroyed.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  CheckFailure(const CheckFailure&) = delete;
  CheckFailure& operator=(const CheckFailure&) = delete;
  [[noreturn]] ~CheckFailure();
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

template <typename A, typename B>
std::string FormatPair(const A& a, const B& b) {
  std::ostringstream out;
  out << "(" << a << " vs " << b << ") ";
  return out.str();
}

}  // namespace internal
}  // namespace rilo

#define RILO_CHECK(condition) \
  if (condition) {            \
  } else /* NOLINT */         \
    ::rilo::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()

#define RILO_CHECK_OP(a, op, b)                                                    \
  if ((a)op(b)) {                                                                  \
  } else /* NOLINT */                                                              \
    ::rilo::internal::CheckFailure(__FILE__, __LINE__, #a " " #op " " #b).stream() \
        << ::rilo::internal::FormatPair((a), (b))

#define RILO_CHECK_EQ(a, b) RILO_CHECK_OP(a, ==, b)
#define RILO_CHECK_NE(a, b) RILO_CHECK_OP(a, !=, b)
#define RILO_CHECK_LT(a, b) RILO_CHECK_OP(a, <, b)
#define RILO_CHECK_LE(a, b) RILO_CHECK_OP(a, <=, b)
#define RILO_CHECK_GT(a, b) RILO_CHECK_OP(a, >, b)
#define RILO_CHECK_GE(a, b) RILO_CHECK_OP(a, >=, b)

#endif  // RILO_COMMON_CHECK_H_
