// rilo replay LOG... --to ENDPOINT|RUN: recorded trajectory logs into a running job
// (replay/replayer.h): progress on stderr, a final count on stdout.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/config_flags.h"
#include "common/error.h"
#include "replay/replayer.h"
#include "runner/deployment.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"
#include "transport/endpoint.h"

namespace rilo::cli {
namespace {

namespace fs = std::filesystem;

struct ReplayFlags {
  std::vector<std::string> logs;
  std::string to;
  std::string receiver = "auto";
  std::string weights;
  bool no_weights = false;
  double rate = 0;
  bool loop = false;
  int actor_id = 1000001;
  int max_in_flight = 256;
  double peer_timeout_s = 30;
  double hold_s = 10;
  std::string curve_keys;
  bool quiet = false;
};

// A run folder's config (its deployment section), or the defaults when the folder has no
// config yet (a discriminator started before the learner): the default ipc sockets.
TrainConfig RunConfig(const std::string& run) {
  if (fs::exists(fs::path(run) / "config.pbtxt")) return runner::StoredTrainConfig(run);
  return runner::DefaultTrainConfig();
}

replay::ReplayConfig ConfigOf(const ReplayFlags& f) {
  replay::ReplayConfig c;
  c.logs = f.logs;
  TrainConfig keys;  // only its deployment.curve_keys is read
  if (fs::is_directory(f.to)) {
    const TrainConfig config = RunConfig(f.to);
    keys = config;
    const runner::RoleEndpoints run = runner::ProcessEndpoints(config, f.to);
    if (f.receiver == "discriminator" && !run.imitation) {
      throw InputError("--receiver discriminator: the run in " + f.to +
                       " does not imitate (no demos), so it has no discriminator; accepted "
                       "there: auto or learner");
    }
    // auto: where the actors send (the discriminator when the run imitates, else the learner).
    c.endpoint = f.receiver == "learner" ? run.learner_trajectories() : run.trajectories;
    c.weights_endpoint = run.weights;
  } else {
    if (f.receiver != "auto") {
      throw InputError("--receiver " + f.receiver +
                       " chooses among a run folder's endpoints; --to " + f.to +
                       " is an endpoint (or no folder that exists)");
    }
    if (f.to.find("://") == std::string::npos) {
      throw InputError("--to \"" + f.to +
                       "\" is no run folder that exists, and no endpoint (ipc://PATH or "
                       "tcp://HOST:PORT)");
    }
    transport::CheckEndpoint(f.to, "--to");
    c.endpoint = f.to;
  }
  if (!f.weights.empty()) {
    transport::CheckEndpoint(f.weights, "--weights");
    c.weights_endpoint = f.weights;
  }
  if (f.no_weights) c.weights_endpoint.clear();
  if (!f.curve_keys.empty()) keys.mutable_deployment()->set_curve_keys(f.curve_keys);
  c.curve = runner::RoleSecurity(keys, "replay");
  c.rate = f.rate;
  c.loop = f.loop;
  c.actor_id = f.actor_id;
  c.max_in_flight = f.max_in_flight;
  c.peer_timeout = std::chrono::milliseconds(static_cast<int64_t>(f.peer_timeout_s * 1000));
  c.hold_after_send = std::chrono::milliseconds(static_cast<int64_t>(f.hold_s * 1000));
  return c;
}

std::string Counts(const replay::ReplaySummary& s) {
  char line[256];
  std::snprintf(line, sizeof line, "%llu sent in %.1f s (%.0f/s), %llu whole pass%s",
                static_cast<unsigned long long>(s.sent), s.seconds,
                s.seconds > 0 ? static_cast<double>(s.sent) / s.seconds : 0.0,
                static_cast<unsigned long long>(s.passes), s.passes == 1 ? "" : "es");
  std::string out = line;
  if (s.confirmed >= 0) {
    out += ", " + std::to_string(s.confirmed) + " confirmed by the learner (version " +
           std::to_string(s.policy_version) + ")";
  } else {
    out +=
        " (sent: taken by ZeroMQ; the receiver's counters say what arrived; follow the "
        "learner's weights to have them confirmed)";
  }
  return out;
}

void RunReplay(const ReplayFlags& f) {
  // Handlers first: a Ctrl-C while the logs open still ends with the count (0 sent).
  const std::atomic<bool>& stop = StopOnSignals();
  const replay::ReplayConfig config = ConfigOf(f);
  zmq::context_t context;
  replay::Replayer replayer(context, config);
  std::fprintf(stderr, "replay: %zu log(s) of %s %dx%d %s trajectories to %s%s\n",
               config.logs.size(), replayer.header().env().c_str(), replayer.header().grid_size(),
               replayer.header().grid_size(), replayer.header().move_style().c_str(),
               config.endpoint.c_str(),
               config.weights_endpoint.empty()
                   ? " (no weights endpoint: recorded policy versions, nothing confirmed)"
                   : (", following the learner at " + config.weights_endpoint).c_str());
  const replay::ReplaySummary s = replayer.Run(stop, [&](const replay::ReplaySummary& now) {
    if (!f.quiet) std::fprintf(stderr, "replay: %s\n", Counts(now).c_str());
  });
  for (const replay::LogReplay& log : s.logs) {
    std::printf("%s: %llu trajectories%s%s\n", log.path.c_str(),
                static_cast<unsigned long long>(log.trajectories),
                log.damage.empty() ? "" : "; damage: ", log.damage.c_str());
  }
  std::printf("replay: %s\n", Counts(s).c_str());
  if (!s.peer_lost.empty()) throw PeerLost(s.peer_lost);
  if (s.confirmed >= 0 && s.confirmed < static_cast<int64_t>(s.sent) && !s.stopped) {
    std::printf(
        "replay: %lld sent but not confirmed within %lld s (dropped on the way, or the "
        "learner is slow: its metrics and log say which)\n",
        static_cast<long long>(static_cast<int64_t>(s.sent) - s.confirmed),
        static_cast<long long>(config.confirm_timeout.count() / 1000));
  }
  if (s.stopped) throw Interrupted("replay stopped by a signal");
}

}  // namespace

void AddReplayCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "replay", "stream recorded trajectory logs into a running discriminator or learner");
  auto f = std::make_shared<ReplayFlags>();
  cmd->add_option("logs", f->logs, "trajectory logs (e.g. RUN/records/*.tfrecord), in order")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--to", f->to,
                  "the receiver: an endpoint (ipc://PATH, tcp://HOST:PORT), or a run folder whose "
                  "roles run as processes")
      ->required();
  cmd->add_option("--receiver", f->receiver,
                  "with a run folder: auto (where its actors send), discriminator, or learner "
                  "(past the discriminator: for scored_trajectories)")
      ->check(CLI::IsMember({"auto", "discriminator", "learner"}))
      ->capture_default_str();
  cmd->add_option("--weights", f->weights,
                  "the learner's weights endpoint (default with a run folder: the run's): stamp "
                  "the current policy version, pace on its receipts, confirm at the end");
  cmd->add_flag("--no-weights", f->no_weights,
                "do not follow the learner: keep the recorded versions, confirm nothing");
  cmd->add_option("--rate", f->rate, "trajectories per second (0: as fast as taken)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--loop", f->loop, "start again after the last log, until Ctrl-C");
  cmd->add_option("--actor-id", f->actor_id,
                  "the sender id of the stamps (actors have 0-1000000; default above them)")
      ->check(CLI::Range(0, 2147483647))
      ->capture_default_str();
  cmd->add_option("--max-in-flight", f->max_in_flight,
                  "with weights: trajectories sent and not yet confirmed before it waits")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--peer-timeout", f->peer_timeout_s,
                  "seconds to wait for the receiver, the weights or a receipt before exit code 3 "
                  "(0: forever)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--hold", f->hold_s,
                  "without weights: seconds to stay connected after the last send, for the "
                  "receiver to read what is queued (it is lost when the replay disconnects "
                  "first)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--curve-keys", f->curve_keys,
                  "a secured job's key folder (rilo keys): connect with its clients/replay.key "
                  "(default with a run folder: the run's deployment.curve_keys)");
  cmd->add_flag("--quiet", f->quiet, "no progress lines");
  cmd->footer(
      "A damaged log replays its whole records and the count says what was skipped. The "
      "receiver counts what it drops (its log and metrics); with the learner's weights, the "
      "final line says how many the learner confirmed.");
  cmd->callback([f] { RunReplay(*f); });
}

}  // namespace rilo::cli
