// The endpoints rilo's processes meet at: ipc://PATH (one machine) or tcp://HOST:PORT. inproc://
// joins the threads of one process only (rilo train, the tests), so a process-to-process
// endpoint must not be one.
// Thread safety: pure functions.
#ifndef RILO_TRANSPORT_ENDPOINT_H_
#define RILO_TRANSPORT_ENDPOINT_H_

#include <string>

namespace rilo::transport {

// What is wrong with `endpoint` as a process-to-process endpoint, as words that follow its
// quoted value ("has no path; accepted: ...", "needs a host and a port 1-65535 ..."), or ""
// when it is one. An ipc:// path must fit a Unix socket address (107 bytes on Linux).
std::string EndpointProblem(const std::string& endpoint);

// Throws InputError "<where> = "<endpoint>" <problem>" when EndpointProblem finds one.
void CheckEndpoint(const std::string& endpoint, const std::string& where);

}  // namespace rilo::transport

#endif  // RILO_TRANSPORT_ENDPOINT_H_
