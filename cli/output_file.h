// Output files of commands: a file a command creates is removed again when the command fails
// before finishing it, so an error leaves no half-made output behind.
// Thread safety: one guard per command run, on main's thread.
#ifndef RILO_CLI_OUTPUT_FILE_H_
#define RILO_CLI_OUTPUT_FILE_H_

#include <exception>
#include <filesystem>
#include <string>
#include <system_error>

namespace rilo::cli {

class RemoveOnFailure {
 public:
  // A file that exists already is left alone (commands refuse to replace one without
  // --force, and with --force the old one is gone either way).
  explicit RemoveOnFailure(std::string path)
      : path_(std::move(path)),
        existed_(std::filesystem::exists(path_, ignored_)),
        exceptions_(std::uncaught_exceptions()) {}
  ~RemoveOnFailure() {
    if (!existed_ && std::uncaught_exceptions() > exceptions_) {
      std::filesystem::remove(path_, ignored_);
    }
  }
  // The file stays even if the command fails from here on (a partial log kept on purpose).
  void Keep() { existed_ = true; }
  RemoveOnFailure(const RemoveOnFailure&) = delete;
  RemoveOnFailure& operator=(const RemoveOnFailure&) = delete;

 private:
  std::string path_;
  std::error_code ignored_;
  bool existed_;
  int exceptions_;
};

}  // namespace rilo::cli

#endif  // RILO_CLI_OUTPUT_FILE_H_
