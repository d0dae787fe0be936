#include "common/thread_name.h"

#include <pthread.h>

namespace rilo {

void NameThisThread(const std::string& name) {
  // 16 bytes with the terminator: longer names make pthread_setname_np fail with ERANGE.
  pthread_setname_np(pthread_self(), name.substr(0, 15).c_str());
}

std::string ThisThreadName() {
  char name[16] = {};
  if (pthread_getname_np(pthread_self(), name, sizeof name) != 0) return "";
  return name;
}

}  // namespace rilo
