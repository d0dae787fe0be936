#include "replay/replayer.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <optional>
#include <random>
#include <thread>

#include "common/error.h"
#include "rilo/messages.pb.h"
#include "trajectory_log/trajectory_log.h"
#include "transport/envelope.h"

namespace rilo::replay {
namespace {

using Clock = std::chrono::steady_clock;

RecordReaderOptions Tolerant() {
  RecordReaderOptions options;
  options.mode = ReadMode::kTolerant;
  return options;
}

std::string Kind(const LogHeader& h) {
  if (h.env() == "doom-myway") {
    return h.env() + " " + h.doom().spawn() + " spawn " + h.move_style() + " " +
           std::to_string(h.doom().action_repeat()) + " tics per action";
  }
  return h.env() + " " + std::to_string(h.grid_size()) + "x" + std::to_string(h.grid_size()) + " " +
         h.move_style();
}

std::string Seconds(std::chrono::milliseconds d) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", 1e-3 * static_cast<double>(d.count()));
  return text;
}

// The learner's side as the replayer follows it: the newest version and this sender's receipt.
class WeightsFollower {
 public:
  WeightsFollower(zmq::context_t& context, const std::string& endpoint,
                  const transport::SocketOptions& options, int actor_id, uint64_t incarnation)
      : socket_(transport::MakeSocket(context, zmq::socket_type::sub, options)),
        actor_id_(actor_id),
        incarnation_(incarnation) {
    socket_.set(zmq::sockopt::conflate, 1);
    socket_.set(zmq::sockopt::subscribe, "");
    transport::Connect(socket_, endpoint, options);
  }

  // Takes what is waiting, waiting up to `wait` for the first message; true when one came.
  bool Take(std::chrono::milliseconds wait) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    bool took = false;
    zmq::message_t frame;
    // A signal (Ctrl-C) interrupts the wait: the caller looks at its stop flag and asks again.
    try {
      if (zmq::poll(&item, 1, wait) <= 0) return false;
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) return false;
      throw;
    }
    while (Receive(&frame)) {
      if (frame.more() ||
          !transport::ParseEnvelope(frame, Envelope::kPolicyUpdate, &envelope_).empty()) {
        continue;  // not for us to judge: actors count malformed weights
      }
      const PolicyUpdate& update = envelope_.policy_update();
      version_ = std::max(version_, update.version());
      for (const Receipt& r : update.receipts()) {
        if (r.actor_id() == actor_id_ && r.incarnation() == incarnation_) {
          confirmed_ = std::max(confirmed_, static_cast<int64_t>(r.next_sequence()));
        }
      }
      took = true;
    }
    return took;
  }

  int64_t version() const { return version_; }
  int64_t confirmed() const { return confirmed_; }

 private:
  bool Receive(zmq::message_t* frame) {
    try {
      return socket_.recv(*frame, zmq::recv_flags::dontwait).has_value();
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) return false;
      throw;
    }
  }

  zmq::socket_t socket_;
  int actor_id_;
  uint64_t incarnation_;
  Envelope envelope_;
  int64_t version_ = -1;
  int64_t confirmed_ = 0;
};

}  // namespace

uint64_t ReplaySummary::skipped() const {
  uint64_t total = 0;
  for (const LogReplay& log : logs) total += log.skipped;
  return total;
}

Replayer::Replayer(zmq::context_t& context, ReplayConfig config)
    : context_(context), config_(std::move(config)) {
  if (config_.logs.empty()) throw InputError("no trajectory log to replay");
  if (!(config_.rate >= 0)) {
    throw InputError("rate " + std::to_string(config_.rate) + ": accepted: >= 0 (0: no limit)");
  }
  if (config_.max_in_flight < 1) {
    throw InputError("max_in_flight " + std::to_string(config_.max_in_flight) + ": accepted: >= 1");
  }
  for (const std::string& path : config_.logs) {
    const LogHeader header = trajlog::TrajectoryLogReader::OpenFile(path, Tolerant()).header();
    if (&path == &config_.logs.front()) {
      header_ = header;
    } else if (Kind(header) != Kind(header_)) {
      throw InputError(path + " holds " + Kind(header) + " trajectories, " + config_.logs.front() +
                       " " + Kind(header_) + "; replay logs of one kind at a time");
    }
  }
}

ReplaySummary Replayer::Run(const std::atomic<bool>& stop, const Progress& progress) {
  const Clock::time_point start = Clock::now();
  ReplaySummary summary;
  try {
    Send(stop, progress, &summary);
  } catch (const PeerLost& e) {
    summary.peer_lost = e.what();
  }
  summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

void Replayer::Send(const std::atomic<bool>& stop, const Progress& progress,
                    ReplaySummary* summary_out) {
  ReplaySummary& summary = *summary_out;
  const Clock::time_point start = Clock::now();
  const uint64_t incarnation = (static_cast<uint64_t>(std::random_device{}()) << 32) ^
                               std::random_device{}() ^
                               static_cast<uint64_t>(start.time_since_epoch().count());
  transport::SocketOptions options;
  options.send_high_water_mark = 32;  // a short queue: what is sent is near what arrived
  options.send_timeout = std::chrono::milliseconds(100);
  options.curve = config_.curve;
  zmq::socket_t out = transport::MakeSocket(context_, zmq::socket_type::push, options);
  // Queue only to a receiver that is there: with none, a send waits (and times out) instead
  // of filling a queue that would be dropped at the end.
  out.set(zmq::sockopt::immediate, 1);
  // What is queued when Run ends still goes out, within a bound.
  out.set(zmq::sockopt::linger, 5000);
  transport::Connect(out, config_.endpoint, options);

  std::optional<WeightsFollower> weights;
  const auto past = [&](Clock::time_point since) {
    return config_.peer_timeout.count() > 0 && Clock::now() - since > config_.peer_timeout;
  };
  if (!config_.weights_endpoint.empty()) {
    transport::SocketOptions weights_options;
    weights_options.curve = config_.curve;
    weights.emplace(context_, config_.weights_endpoint, weights_options, config_.actor_id,
                    incarnation);
    const Clock::time_point since = Clock::now();
    while (weights->version() < 0) {
      if (stop.load()) {
        summary.stopped = true;
        return;
      }
      weights->Take(std::chrono::milliseconds(100));
      if (past(since)) {
        throw PeerLost("no weights from the learner at " + config_.weights_endpoint + " within " +
                       Seconds(config_.peer_timeout));
      }
    }
    summary.confirmed = 0;
  }

  Clock::time_point last_progress = Clock::now();
  const auto update = [&](bool final) {
    summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (weights) {
      summary.confirmed = weights->confirmed();
      summary.policy_version = weights->version();
    }
    if (progress && (final || Clock::now() - last_progress >= config_.progress_interval)) {
      last_progress = Clock::now();
      progress(summary);
    }
  };

  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  TrajectoryMessage* message = envelope.mutable_trajectory();
  message->mutable_stamp()->set_actor_id(config_.actor_id);
  message->mutable_stamp()->set_incarnation(incarnation);
  std::string bytes;
  // Sends one trajectory, pacing on the rate and the receipts; false when `stop` came first.
  const auto send = [&](Trajectory* t) {
    if (config_.rate > 0) {
      const Clock::time_point due =
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                      static_cast<double>(summary.sent) / config_.rate));
      while (Clock::now() < due) {
        if (stop.load()) return false;
        std::this_thread::sleep_for(
            std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(50)));
      }
    }
    if (weights) {
      weights->Take(std::chrono::milliseconds(0));
      const Clock::time_point since = Clock::now();
      while (static_cast<int64_t>(summary.sent) - weights->confirmed() >= config_.max_in_flight) {
        if (stop.load()) return false;
        weights->Take(std::chrono::milliseconds(100));
        if (past(since)) {
          throw PeerLost("no receipt from the learner at " + config_.weights_endpoint + " for " +
                         Seconds(config_.peer_timeout) + " with " +
                         std::to_string(config_.max_in_flight) + " trajectories unconfirmed");
        }
      }
      t->set_policy_version(weights->version());
    }
    // The log-probabilities travel beside the trajectory, as an actor sends them.
    message->mutable_behaviour_log_probs()->Swap(t->mutable_behaviour_log_probs());
    t->clear_behaviour_log_probs();
    message->mutable_trajectory()->Swap(t);
    message->mutable_stamp()->set_sequence(summary.sent);
    envelope.SerializeToString(&bytes);
    const Clock::time_point since = Clock::now();
    while (!transport::SendFrame(out, bytes)) {
      if (stop.load()) return false;
      if (past(since)) {
        throw PeerLost("nobody took a trajectory at " + config_.endpoint + " for " +
                       Seconds(config_.peer_timeout));
      }
    }
    ++summary.sent;
    update(false);
    return true;
  };

  Trajectory t;
  while (!summary.stopped) {
    const uint64_t sent_before = summary.sent;
    for (const std::string& path : config_.logs) {
      auto reader = trajlog::TrajectoryLogReader::OpenFile(path, Tolerant());
      uint64_t read = 0;
      while (!summary.stopped && reader.Next(&t)) {
        ++read;
        summary.stopped = !send(&t);
      }
      if (summary.passes == 0) {
        LogReplay log{path, read, reader.framing_report().problem_count + reader.rejected_records(),
                      reader.clean() ? "" : reader.Summary()};
        summary.logs.push_back(std::move(log));
      }
      if (summary.stopped) break;
    }
    if (summary.stopped) break;
    ++summary.passes;
    // A loop over logs without a trajectory would spin: one pass says it all.
    if (!config_.loop || summary.sent == sent_before) break;
    summary.stopped = stop.load();
  }

  if (!weights && !summary.stopped) {
    const Clock::time_point until = Clock::now() + config_.hold_after_send;
    while (Clock::now() < until && !stop.load()) {
      std::this_thread::sleep_for(
          std::min<Clock::duration>(until - Clock::now(), std::chrono::milliseconds(50)));
    }
  }
  if (weights && !summary.stopped) {
    const Clock::time_point since = Clock::now();
    while (weights->confirmed() < static_cast<int64_t>(summary.sent) && !stop.load() &&
           Clock::now() - since < config_.confirm_timeout) {
      weights->Take(std::chrono::milliseconds(100));
    }
  }
  update(true);
}

}  // namespace rilo::replay
