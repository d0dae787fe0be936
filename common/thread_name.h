// Names the calling thread for `top -H`, `ps -L`, perf and gdb, so that each role of an
// embedded run is visible as itself ("rilo-disc", "rilo-actor-0", ...). Linux keeps 15
// characters; a longer name is cut. Thread-safe: each thread names only itself.
#ifndef RILO_COMMON_THREAD_NAME_H_
#define RILO_COMMON_THREAD_NAME_H_

#include <string>

namespace rilo {

void NameThisThread(const std::string& name);

// The calling thread's name (empty where the platform does not say).
std::string ThisThreadName();

}  // namespace rilo

#endif  // RILO_COMMON_THREAD_NAME_H_
