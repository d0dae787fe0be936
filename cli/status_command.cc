// rilo status RUN: the role processes of a job as their heartbeats show them
// (runner/heartbeat.h): state, pid and host, incarnation, uptime, heartbeat age, policy
// version, v, states/s and every counter. rilo status --endpoint E: what the learner's weights
// stream at E says (version, v, the actors' receipts), for a host that does not share the run
// folder.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <zmq.hpp>

#include "cli/commands.h"
#include "common/error.h"
#include "common/progress.h"
#include "rilo/messages.pb.h"
#include "runner/deployment.h"
#include "runner/heartbeat.h"
#include "transport/endpoint.h"
#include "transport/envelope.h"
#include "transport/socket.h"

namespace rilo::cli {
namespace {

std::string RoleName(const RoleStatus& s) {
  return s.role() == "actor" || s.role() == "scorer" ? s.role() + " " + std::to_string(s.actor_id())
                                                     : s.role();
}

void PrintStatus(const std::string& run) {
  if (!std::filesystem::is_directory(std::filesystem::path(run) / "status")) {
    throw InputError(run +
                     " has no status/ folder: no role process (rilo learner, "
                     "discriminator, scorer, actor; deploy/launch.sh) has run there");
  }
  const int64_t now = runner::NowUnixMs();
  const std::vector<runner::ObservedRole> roles = runner::ReadRoleStatuses(run, now);
  // An actor's lag: how many versions its policy is behind the learner's, as both last said;
  // a scorer's, how many D updates its copy of D is behind the discriminator's.
  int64_t learner_version = -1, discriminator_version = -1;
  for (const runner::ObservedRole& r : roles) {
    if (!r.problem.empty()) continue;
    if (r.status.role() == "learner") learner_version = r.status.policy_version();
    if (r.status.role() == "discriminator") discriminator_version = r.status.policy_version();
  }
  std::printf("%-14s %-12s %-8s %-16s %-8s %-7s %-8s %-5s %-6s %-9s %s\n", "role", "state", "pid",
              "host", "up", "beat", "version", "lag", "v", "states/s", "counters");
  for (const runner::ObservedRole& r : roles) {
    if (!r.problem.empty()) {
      std::printf("%s: %s\n", r.file.c_str(), r.problem.c_str());
      continue;
    }
    const RoleStatus& s = r.status;
    std::string counters;
    for (const Counter& c : s.counters()) {
      counters += (counters.empty() ? "" : ", ") + c.name() + " " + std::to_string(c.value());
    }
    if (s.incarnation() != 0) {
      char incarnation[32];
      std::snprintf(incarnation, sizeof incarnation, "incarnation %016llx, ",
                    static_cast<unsigned long long>(s.incarnation()));
      counters = incarnation + counters;
    }
    const double up = 1e-3 * static_cast<double>(s.heartbeat_unix_ms() - s.started_unix_ms());
    char beat[32];
    std::snprintf(beat, sizeof beat, "%.1fs", r.heartbeat_age_s);
    std::string lag = "-";
    const int64_t ahead = s.role() == "actor"    ? learner_version
                          : s.role() == "scorer" ? discriminator_version
                                                 : -1;
    if (ahead >= 0 && s.policy_version() >= 0) lag = std::to_string(ahead - s.policy_version());
    std::printf("%-14s %-12s %-8d %-16s %-8s %-7s %-8lld %-5s %-6.3f %-9.0f %s\n",
                RoleName(s).c_str(), runner::RoleStateName(r.state), s.pid(), s.host().c_str(),
                FormatDuration(up).c_str(), beat, static_cast<long long>(s.policy_version()),
                lag.c_str(), s.success_rate(), s.states_per_s(), counters.c_str());
  }
  if (roles.empty()) std::printf("(no role status in %s/status)\n", run.c_str());
}

struct EndpointFlags {
  std::string endpoint;
  std::string curve_keys;
  double timeout_s = 5;
};

// Subscribes to the learner's weights (re-published every second) and prints the newest
// message's version, v, the share of the in-flight bound and a line per actor incarnation the
// learner has heard from lately, with the episodes it has received from it.
void PrintEndpointStatus(const EndpointFlags& f) {
  const std::string problem = transport::EndpointProblem(f.endpoint);
  if (!problem.empty()) throw InputError("--endpoint " + f.endpoint + " " + problem);
  if (f.timeout_s <= 0) {
    throw InputError("--timeout " + std::to_string(f.timeout_s) + " is invalid; accepted: > 0");
  }
  TrainConfig keys;  // only its deployment.curve_keys is read
  keys.mutable_deployment()->set_curve_keys(f.curve_keys);
  transport::SocketOptions options;
  options.curve = runner::RoleSecurity(keys, "replay");
  zmq::context_t context;
  zmq::socket_t socket = transport::MakeSocket(context, zmq::socket_type::sub, options);
  socket.set(zmq::sockopt::subscribe, "");
  transport::Connect(socket, f.endpoint, options);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(f.timeout_s * 1e3));
  Envelope envelope;
  size_t bytes = 0;
  transport::ReceiveCounters receive;
  while (true) {
    if (std::chrono::steady_clock::now() >= deadline) {
      char waited[32];
      std::snprintf(waited, sizeof waited, "%.1f s", f.timeout_s);
      throw PeerLost("no weights from the learner at " + f.endpoint + " within " + waited +
                     ": no learner runs there, or (with CURVE) this client's key is not "
                     "allowed or the server key is another job's");
    }
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(socket, &receive);
    if (frame && transport::ParseEnvelope(*frame, Envelope::kPolicyUpdate, &envelope).empty()) {
      bytes = frame->size();
      break;
    }
  }
  const PolicyUpdate& u = envelope.policy_update();
  std::printf("learner at %s: version %lld, v %.3f, weights message %.1f kB", f.endpoint.c_str(),
              static_cast<long long>(u.version()), u.success_rate(),
              static_cast<double>(bytes) / 1e3);
  if (u.in_flight_per_actor() > 0) {
    std::printf(", %u episodes in flight per actor", u.in_flight_per_actor());
  }
  std::printf("\nactor incarnations heard from in the last 10 minutes: %d\n", u.receipts_size());
  for (const Receipt& r : u.receipts()) {
    std::printf("  actor %-8d incarnation %016llx  %llu episodes received\n", r.actor_id(),
                static_cast<unsigned long long>(r.incarnation()),
                static_cast<unsigned long long>(r.next_sequence()));
  }
}

}  // namespace

void AddStatusCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "status", "the role processes of a job: state, heartbeat, version, rate and counters");
  auto run = std::make_shared<std::string>();
  auto endpoint = std::make_shared<EndpointFlags>();
  CLI::Option* run_option = cmd->add_option("run", *run, "the run folder the roles share (--out)");
  CLI::Option* endpoint_option = cmd->add_option(
      "--endpoint", endpoint->endpoint,
      "instead of RUN: the learner's weights endpoint (deployment.weights), for a host without "
      "the run folder");
  run_option->excludes(endpoint_option);
  cmd->add_option("--curve-keys", endpoint->curve_keys,
                  "with --endpoint: the job's key folder (rilo keys; connects as the replay "
                  "client)")
      ->needs(endpoint_option);
  cmd->add_option("--timeout", endpoint->timeout_s,
                  "with --endpoint: seconds to wait for the weights (the learner sends them "
                  "every second)")
      ->capture_default_str()
      ->needs(endpoint_option);
  cmd->footer(
      "Each role process rewrites RUN/status/ROLE.pb every second. A role is live while its "
      "heartbeat is younger than three intervals and a second, UNRESPONSIVE after that (a "
      "stopped process or a hung host), exited when it ended by itself, and KILLED when its "
      "pid on this host is gone without a last status. Uptime and v are the role's own; an "
      "actor's lag is the learner's version less its own, as both last wrote them; a scorer's "
      "version is that of its copy of D, its lag the discriminator's D updates less it. "
      "--endpoint shows what the learner's weights say instead: its version and v, and the "
      "episodes it has received from each actor incarnation (exit 3 when none come).");
  cmd->callback([run, endpoint] {
    if (!endpoint->endpoint.empty()) {
      PrintEndpointStatus(*endpoint);
    } else if (!run->empty()) {
      PrintStatus(*run);
    } else {
      throw InputError("rilo status needs a run folder RUN or --endpoint ENDPOINT");
    }
  });
}

}  // namespace rilo::cli
