#include "transport/endpoint.h"

#include <sys/un.h>

#include <string_view>

#include "common/error.h"

namespace rilo::transport {
namespace {

constexpr std::string_view kIpc = "ipc://";
constexpr std::string_view kTcp = "tcp://";
constexpr const char* kAccepted = "accepted: ipc://PATH or tcp://HOST:PORT";

bool StartsWith(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

std::string EndpointProblem(const std::string& endpoint) {
  if (StartsWith(endpoint, kIpc)) {
    const size_t length = endpoint.size() - kIpc.size();
    const size_t limit = sizeof(sockaddr_un::sun_path) - 1;
    if (length == 0) return std::string("has no path; ") + kAccepted;
    if (length > limit) {
      return "has a path of " + std::to_string(length) + " bytes; the system allows " +
             std::to_string(limit) + " (use a shorter path)";
    }
    return "";
  }
  if (StartsWith(endpoint, kTcp)) {
    const std::string rest = endpoint.substr(kTcp.size());
    const size_t colon = rest.rfind(':');
    const std::string port = colon == std::string::npos ? "" : rest.substr(colon + 1);
    bool digits = !port.empty() && port.size() <= 5;
    for (char c : port) digits = digits && c >= '0' && c <= '9';
    if (colon == 0 || !digits || std::stoi(port) < 1 || std::stoi(port) > 65535) {
      return "needs a host and a port 1-65535 (the peers must know it); accepted: tcp://HOST:PORT";
    }
    return "";
  }
  return std::string("is invalid; ") + kAccepted +
         " (inproc:// joins threads of one process only: rilo train)";
}

void CheckEndpoint(const std::string& endpoint, const std::string& where) {
  const std::string problem = EndpointProblem(endpoint);
  if (problem.empty()) return;
  throw InputError(where + " = \"" + endpoint + "\" " + problem);
}

}  // namespace rilo::transport
