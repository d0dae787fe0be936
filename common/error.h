// Typed errors for failures that come from outside the program. They are thrown where the
// problem is found and caught at a module edge (a command's main, a service loop), which
// reports them with their source. Thread-safe: plain value types.
#ifndef RILO_COMMON_ERROR_H_
#define RILO_COMMON_ERROR_H_

#include <stdexcept>
#include <string>

namespace rilo {

// Bad input: a flag, a config value, a damaged or foreign file. The message names the bad
// value and what is accepted.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input file's contents are wrong: damaged (a checksum fails, a cut record), foreign (not
// a rilo file), or of another kind than asked for (demos of another env). A kind of
// InputError; commands exit 1 for it where a wrong command line or config exits 2.
class DataError : public InputError {
 public:
  using InputError::InputError;
};

// The operating system refused a file operation; the message holds the path and errno text.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A long command stopped by SIGINT / SIGTERM after saving what it had done (a final
// checkpoint, a log marked partial). Commands exit 130 for it, as shells do for Ctrl-C.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A role of a distributed job waited longer than its deadline for a peer (the learner's
// weights, any trajectory, room in a full queue). The message names the peer's endpoint and
// the wait. A role stops for it after saving its state; commands exit 3 for it.
class PeerLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "what: path: strerror(errno)", for IoError messages.
std::string ErrnoMessage(const std::string& what, const std::string& path, int error_number);

}  // namespace rilo

#endif  // RILO_COMMON_ERROR_H_
