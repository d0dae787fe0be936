// rilo status RUN: the role processes of a job as their heartbeats show them
// (runner/heartbeat.h): state, pid and host, incarnation, uptime, heartbeat age, policy
// version, v, states/s and every counter.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "common/error.h"
#include "common/progress.h"
#include "runner/heartbeat.h"

namespace rilo::cli {
namespace {

std::string RoleName(const RoleStatus& s) {
  return s.role() == "actor" ? "actor " + std::to_string(s.actor_id()) : s.role();
}

void PrintStatus(const std::string& run) {
  if (!std::filesystem::is_directory(std::filesystem::path(run) / "status")) {
    throw InputError(run +
                     " has no status/ folder: no role process (rilo learner, "
                     "discriminator, actor; deploy/launch.sh) has run there");
  }
  const int64_t now = runner::NowUnixMs();
  const std::vector<runner::ObservedRole> roles = runner::ReadRoleStatuses(run, now);
  std::printf("%-14s %-12s %-8s %-16s %-8s %-7s %-8s %-6s %-9s %s\n", "role", "state", "pid",
              "host", "up", "beat", "version", "v", "states/s", "counters");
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
    std::printf("%-14s %-12s %-8d %-16s %-8s %-7s %-8lld %-6.3f %-9.0f %s\n", RoleName(s).c_str(),
                runner::RoleStateName(r.state), s.pid(), s.host().c_str(),
                FormatDuration(up).c_str(), beat, static_cast<long long>(s.policy_version()),
                s.success_rate(), s.states_per_s(), counters.c_str());
  }
  if (roles.empty()) std::printf("(no role status in %s/status)\n", run.c_str());
}

}  // namespace

void AddStatusCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "status", "the role processes of a job: state, heartbeat, version, rate and counters");
  auto run = std::make_shared<std::string>();
  cmd->add_option("run", *run, "the run folder the roles share (--out)")->required();
  cmd->footer(
      "Each role process rewrites RUN/status/ROLE.pb every second. A role is live while its "
      "heartbeat is younger than three intervals and a second, UNRESPONSIVE after that (a "
      "stopped process or a hung host), exited when it ended by itself, and KILLED when its "
      "pid on this host is gone without a last status. Uptime and v are the role's own.");
  cmd->callback([run] { PrintStatus(*run); });
}

}  // namespace rilo::cli
