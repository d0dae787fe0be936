#include "runner/deployment.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "common/error.h"
#include "transport/endpoint.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

constexpr std::string_view kIpc = "ipc://";

// `value`, or the default ipc socket `name` in the run folder; checked either way.
std::string Resolve(const std::string& value, const std::string& field, const std::string& out,
                    const std::string& name) {
  const std::string endpoint =
      value.empty() ? "ipc://" + (fs::absolute(out) / "sockets" / name).lexically_normal().string()
                    : value;
  const std::string problem = transport::EndpointProblem(endpoint);
  if (problem.empty()) return endpoint;
  throw InputError("deployment." + field + " = \"" + endpoint + "\" " + problem +
                   (value.empty() ? "; it is the run folder's: set deployment." + field : ""));
}

}  // namespace

std::string RoleEndpoints::BindAddress(const std::string& endpoint) const {
  constexpr std::string_view kTcp = "tcp://";
  if (bind_host.empty() || endpoint.rfind(kTcp, 0) != 0) return endpoint;
  const size_t colon = endpoint.rfind(':');
  return std::string(kTcp) + bind_host + endpoint.substr(colon);
}

RoleEndpoints InprocEndpoints(bool imitation, int scorers) {
  RoleEndpoints e;
  e.imitation = imitation;
  e.scorers = imitation ? scorers : 0;
  e.scoring = "inproc://rilo-scoring";
  e.discriminator_weights = "inproc://rilo-discriminator-weights";
  e.trajectories = imitation ? "inproc://rilo-actor-trajectories" : "inproc://rilo-trajectories";
  e.scored_trajectories = "inproc://rilo-trajectories";
  e.weights = "inproc://rilo-weights";
  return e;
}

RoleEndpoints ProcessEndpoints(const TrainConfig& config, const std::string& out) {
  const Deployment& d = config.deployment();
  if (d.peer_timeout_s() < 0) {
    throw InputError("deployment.peer_timeout_s = " + std::to_string(d.peer_timeout_s()) +
                     " is invalid; accepted: 0 (wait forever) or more seconds");
  }
  RoleEndpoints e;
  e.imitation = !config.demos().empty();
  e.trajectories = Resolve(d.trajectories(), "trajectories", out, "trajectories");
  e.scored_trajectories =
      Resolve(d.scored_trajectories(), "scored_trajectories", out, "scored_trajectories");
  e.weights = Resolve(d.weights(), "weights", out, "weights");
  e.scorers = e.imitation ? config.discriminator_scorers() : 0;
  e.scoring = Resolve(d.scoring(), "scoring", out, "scoring");
  e.discriminator_weights =
      Resolve(d.discriminator_weights(), "discriminator_weights", out, "discriminator_weights");
  std::vector<std::string> used = {e.trajectories, e.weights};
  if (e.imitation) used.push_back(e.scored_trajectories);
  if (e.scorers > 0) used.insert(used.end(), {e.scoring, e.discriminator_weights});
  std::vector<std::string> sorted = used;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    std::string list;
    for (const std::string& u : used) list += (list.empty() ? "" : ", ") + u;
    throw InputError("deployment: the endpoints in use must all differ (they are " + list +
                     ": trajectories, weights" + (e.imitation ? ", scored_trajectories" : "") +
                     (e.scorers > 0 ? ", scoring, discriminator_weights" : "") + ")");
  }
  if (d.bind_host().find_first_of(":/ \t[]") != std::string::npos) {
    throw InputError("deployment.bind_host = \"" + d.bind_host() +
                     "\" is invalid; accepted: an interface name, an IPv4 address or * (no "
                     "port, no scheme)");
  }
  e.bind_host = d.bind_host();
  e.peer_timeout = std::chrono::seconds(d.peer_timeout_s());
  e.max_episodes_in_flight = 2 * config.batch_episodes();
  return e;
}

transport::SocketOptions RoleSocketOptions(const TrainConfig& config) {
  transport::SocketOptions sockets;
  sockets.send_high_water_mark = std::max(1, config.batch_episodes() / 2);
  sockets.receive_high_water_mark = std::max(1, config.batch_episodes() / 2);
  return sockets;
}

std::shared_ptr<const transport::CurveSecurity> RoleSecurity(const TrainConfig& config,
                                                             const std::string& role) {
  const std::string& dir = config.deployment().curve_keys();
  if (dir.empty()) return nullptr;
  const transport::KeyFolder keys{dir};
  auto security = std::make_shared<transport::CurveSecurity>();
  if (role == "learner" || role == "discriminator") {
    security->server = transport::ReadKeyFile(keys.server_key(), /*need_secret=*/true);
  }
  if (role != "learner") {
    security->client = transport::ReadKeyFile(keys.client_key(role), /*need_secret=*/true);
    security->server_public_key =
        transport::ReadKeyFile(keys.server_public(), /*need_secret=*/false).public_key;
  }
  return security;
}

void PrepareToBind(const std::string& endpoint) {
  if (endpoint.compare(0, kIpc.size(), kIpc) != 0) return;
  const fs::path folder = fs::path(endpoint.substr(kIpc.size())).parent_path();
  std::error_code error;
  if (!folder.empty()) fs::create_directories(folder, error);
  if (error)
    throw IoError("cannot make " + folder.string() + " for " + endpoint + ": " + error.message());
}

}  // namespace rilo::runner
