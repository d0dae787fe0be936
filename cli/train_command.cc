// rilo train: the learner and N actor threads in one process, talking over inproc:// ZeroMQ
// sockets exactly as they would across processes. Writes <out>/metrics.csv (one row per
// update) and <out>/policy.pb (the final weights, written atomically; also every 50 updates).
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "actor/actor.h"
#include "actor/actor_service.h"
#include "cli/commands.h"
#include "common/error.h"
#include "common/progress.h"
#include "learner/learner.h"
#include "learner/learner_service.h"
#include "model/policy_snapshot.h"

namespace rilo::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct TrainFlags {
  GridFlags grid;
  std::string reward = "dense";
  std::string out;
  uint64_t steps = 2000000;
  int actors = 1;
  int envs = 64;
  int batch = 64;
  uint64_t seed = 1;
  double trap_probability = 0.15;
  double epsilon = 0.05;
  std::string head = "auto";
  int channels = 16;
  int hidden = 256;
  learner::LearnerConfig learner;
  bool print_config = false;
  bool force = false;
};

void PrintConfig(const TrainFlags& f, const env::GridConfig& grid,
                 const model::PolicyNetworkConfig& net) {
  std::printf(
      "env %s, moves %s, size %d, max_actions %d, trap_probability %.3f, reward %s\n"
      "network: input %s, conv_layers %d, channels %d, norm_groups %d, head %s, hidden %d, "
      "features %d, actions %d\n"
      "actors %d x %d envs, epsilon %.3f, batch %d episodes, budget %llu env steps, seed %llu\n"
      "learner: gamma %.3f, lr %.2e, value_coef %.3f, entropy_coef %.4f, huber %.2f, "
      "trace_lambda %.2f, rho_bar %.2f, c_bar %.2f, value_clip %.2f, grad_clip %.2f\n",
      f.grid.env.c_str(), f.grid.moves.c_str(), grid.size, grid.max_actions, grid.trap_probability,
      f.reward.c_str(), net.input == model::InputEncoding::kPlanes ? "planes" : "paper",
      net.conv_layers, net.channels, net.norm_groups,
      net.head == model::HeadKind::kLstm ? "lstm" : "ff", net.hidden, net.num_features,
      net.num_actions, f.actors, f.envs, f.epsilon, f.batch,
      static_cast<unsigned long long>(f.steps), static_cast<unsigned long long>(f.seed),
      f.learner.gamma, f.learner.learning_rate, f.learner.value_coef, f.learner.entropy_coef,
      f.learner.huber_delta, f.learner.trace_lambda, f.learner.rho_bar, f.learner.c_bar,
      f.learner.value_clip, f.learner.grad_clip);
}

void RunTrain(TrainFlags f) {
  env::GridConfig grid;
  grid.kind = env::ParseGridKind(f.grid.env);
  grid.moves = env::ParseMoveStyle(f.grid.moves);
  grid.size = f.grid.size;
  grid.reward = env::ParseRewardKind(f.reward);
  grid.trap_probability = f.trap_probability;
  grid = env::ValidateGridConfig(grid);
  model::PolicyNetworkConfig sizes;
  sizes.channels = f.channels;
  sizes.hidden = f.hidden;
  if (f.head == "auto") {
    sizes.head = grid.kind == env::GridKind::kPartial ? model::HeadKind::kLstm
                                                      : model::HeadKind::kFeedForward;
  } else {
    sizes.head = f.head == "lstm" ? model::HeadKind::kLstm : model::HeadKind::kFeedForward;
  }
  const model::PolicyNetworkConfig network = actor::NetworkConfigFor(grid, sizes);
  model::ValidatePolicyNetworkConfig(network);
  f.learner.epsilon = f.epsilon;
  learner::ValidateLearnerConfig(f.learner);
  if (f.print_config) {
    PrintConfig(f, grid, network);
    return;
  }
  if (f.out.empty()) throw InputError("--out is required (the run folder)");
  const std::filesystem::path out(f.out);
  if (std::filesystem::exists(out / "metrics.csv") && !f.force) {
    throw InputError(f.out + " already holds a run; pass --force to start over there");
  }
  std::filesystem::create_directories(out);
  PrintConfig(f, grid, network);

  torch::set_num_threads(1);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  zmq::context_t context;
  learner::Learner learner(grid, network, f.learner, f.seed);
  std::FILE* csv = std::fopen((out / "metrics.csv").c_str(), "w");
  if (csv == nullptr) throw IoError("cannot create " + (out / "metrics.csv").string());
  std::fprintf(csv,
               "version,env_steps,elapsed_s,states_per_s,episodes,success,v,mean_length,"
               "mean_return,policy_loss,value_loss,entropy,grad_norm,policy_lag,"
               "max_policy_lag\n");
  ProgressReporter progress("train", f.steps, "steps");
  const auto start = std::chrono::steady_clock::now();
  uint64_t learned_steps = 0;
  PolicyUpdate weights;
  auto save = [&] {
    learner.MakePolicyUpdate(&weights);
    model::WriteSnapshot((out / "policy.pb").string(),
                         model::MakeSnapshot(grid, network, weights, learned_steps));
  };

  // A short trajectory queue keeps the policy lag small: when the learner falls behind, the
  // actors wait instead of acting on ever older weights (inproc capacity is both marks).
  transport::SocketOptions sockets;
  sockets.send_high_water_mark = std::max(1, f.batch / 2);
  sockets.receive_high_water_mark = std::max(1, f.batch / 2);
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = f.batch;
  service_config.sockets = sockets;
  service_config.max_env_steps = f.steps;
  learner::LearnerService service(
      context, service_config, &learner, [&](const learner::UpdateMetrics& m) {
        learned_steps += static_cast<uint64_t>(m.states);
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double rate = elapsed > 0 ? static_cast<double>(learned_steps) / elapsed : 0;
        std::fprintf(
            csv, "%lld,%llu,%.3f,%.1f,%lld,%.4f,%.4f,%.3f,%.4f,%.5f,%.5f,%.4f,%.4f,%.3f,%lld\n",
            static_cast<long long>(m.version), static_cast<unsigned long long>(learned_steps),
            elapsed, rate, static_cast<long long>(m.episodes), m.success, m.v, m.mean_length,
            m.mean_return, m.policy_loss, m.value_loss, m.entropy, m.grad_norm, m.policy_lag,
            static_cast<long long>(m.max_policy_lag));
        if (m.version % 50 == 0) {
          std::fflush(csv);
          save();
        }
        if (progress.Due()) {
          char detail[160];
          std::snprintf(detail, sizeof detail, "update %lld, success %.3f, v %.3f, entropy %.2f",
                        static_cast<long long>(m.version), m.success, m.v, m.entropy);
          progress.Update(learned_steps, detail);
        }
      });

  std::atomic<bool> actors_stop{false};
  std::vector<std::unique_ptr<actor::Actor>> actors;
  std::vector<std::unique_ptr<actor::ActorService>> actor_services;
  std::vector<std::thread> threads;
  for (int i = 0; i < f.actors; ++i) {
    actor::ActorConfig config;
    config.env = grid;
    config.num_envs = f.envs;
    config.epsilon = f.epsilon;
    config.actor_id = i;
    config.seed = f.seed;
    actors.push_back(std::make_unique<actor::Actor>(config, network));
    actor::ActorServiceConfig actor_service_config;
    actor_service_config.sockets = sockets;
    actor_services.push_back(
        std::make_unique<actor::ActorService>(context, actor_service_config, actors.back().get()));
  }
  // The learner binds before any actor connects.
  std::promise<void> bound;
  std::thread learner_thread([&] {
    service.Run(g_stop, [&](const std::string&, const std::string&) { bound.set_value(); });
    actors_stop.store(true);
  });
  bound.get_future().wait();
  for (auto& s : actor_services) {
    threads.emplace_back([&actors_stop, svc = s.get()] { svc->Run(actors_stop); });
  }
  learner_thread.join();
  actors_stop.store(true);
  for (std::thread& t : threads) t.join();
  save();
  std::fclose(csv);
  progress.Finish(learned_steps);
  const auto& c = service.counters();
  std::printf("%s after %llu env steps, %lld updates; v %.3f\n", g_stop.load() ? "stopped" : "done",
              static_cast<unsigned long long>(learned_steps),
              static_cast<long long>(learner.version()), learner.success_rate());
  std::printf(
      "messages: %llu received, %llu malformed, %llu rejected, %llu stale, %llu lost, "
      "%llu weight updates published\n",
      static_cast<unsigned long long>(c.received.load()),
      static_cast<unsigned long long>(c.malformed.load()),
      static_cast<unsigned long long>(c.rejected.load()),
      static_cast<unsigned long long>(c.stale.load()),
      static_cast<unsigned long long>(c.lost.load()),
      static_cast<unsigned long long>(c.published.load()));
  std::printf("wrote %s and %s\n", (out / "policy.pb").c_str(), (out / "metrics.csv").c_str());
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("train", "train a policy with A2C (learner + actors)");
  auto f = std::make_shared<TrainFlags>();
  AddGridFlags(cmd, &f->grid);
  cmd->add_option("--reward", f->reward, "dense (shaped, for experts) or sparse (the task's own)")
      ->check(CLI::IsMember({"dense", "sparse"}))
      ->capture_default_str();
  cmd->add_option("--out", f->out, "run folder for metrics.csv and policy.pb");
  cmd->add_option("--steps", f->steps, "budget of environment steps to learn from")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))
      ->capture_default_str();
  cmd->add_option("--actors", f->actors, "actor threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--envs", f->envs, "environments per actor")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--batch", f->batch, "episodes per update")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", f->seed, "random seed")->capture_default_str();
  cmd->add_option("--trap-probability", f->trap_probability, "grid-f inner trap rate")
      ->capture_default_str();
  cmd->add_option("--epsilon", f->epsilon, "epsilon-greedy rate of the actors")
      ->capture_default_str();
  cmd->add_option("--head", f->head, "auto (ff for grid-f, lstm for grid-p), ff or lstm")
      ->check(CLI::IsMember({"auto", "ff", "lstm"}))
      ->capture_default_str();
  cmd->add_option("--channels", f->channels, "encoder channels")->capture_default_str();
  cmd->add_option("--hidden", f->hidden, "head width")->capture_default_str();
  cmd->add_option("--lr", f->learner.learning_rate, "Adam learning rate")->capture_default_str();
  cmd->add_option("--gamma", f->learner.gamma, "discount")->capture_default_str();
  cmd->add_option("--entropy", f->learner.entropy_coef, "entropy bonus")->capture_default_str();
  cmd->add_flag("--print-config", f->print_config, "print the effective config and exit");
  cmd->add_flag("--force", f->force, "start over in a folder that holds a run");
  cmd->callback([f] { RunTrain(*f); });
}

}  // namespace rilo::cli
