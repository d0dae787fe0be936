#include "discriminator_service/discriminator.h"

#include <torch/torch.h>

#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "discriminator_service/discriminator_network.h"
#include "env/grid_map.h"
#include "env/grid_observation.h"
#include "model/weights.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::discriminator {
namespace {

DiscriminatorNetworkConfig NetworkConfigOf(const env::ObservationSpec& spec,
                                           const DiscriminatorConfig& config) {
  DiscriminatorNetworkConfig c;
  c.encoder.height = spec.height;
  c.encoder.width = spec.width;
  c.encoder.num_features = spec.num_features;
  c.encoder.conv_layers = config.conv_layers;
  c.encoder.channels = config.channels;
  c.encoder.norm_groups = config.norm_groups;
  c.encoder.precision = config.precision;
  c.hidden = config.hidden;
  return c;
}

// Checks what scoring relies on: the layout is the run's map size, every position lies on it.
void CheckStates(const Trajectory& t, const env::GridConfig& env) {
  const int64_t cells = int64_t{t.layout().width()} * t.layout().height();
  if (t.layout().width() != env.size || t.layout().height() != env.size ||
      static_cast<int64_t>(t.layout().cells().size()) != cells) {
    throw InputError("trajectory layout is " + std::to_string(t.layout().width()) + "x" +
                     std::to_string(t.layout().height()) + " with " +
                     std::to_string(t.layout().cells().size()) + " cells; the run's maps are " +
                     std::to_string(env.size) + "x" + std::to_string(env.size));
  }
  if (t.positions_size() < 1) throw InputError("trajectory has no states");
  for (int i = 0; i < t.positions_size(); ++i) {
    if (t.positions(i) < 0 || t.positions(i) >= cells) {
      throw InputError("trajectory state " + std::to_string(i) + " is at cell " +
                       std::to_string(t.positions(i)) + ", outside the map");
    }
  }
}

}  // namespace

std::vector<Trajectory> LoadExpertDemos(const std::string& path, const env::GridConfig& env) {
  trajlog::TrajectoryLogReader reader = trajlog::TrajectoryLogReader::OpenFile(path);
  const LogHeader& header = reader.header();
  const std::string want(env::GridKindName(env.kind));
  if (header.env() != want || header.grid_size() != env.size) {
    throw DataError("demo log " + path + " holds " + header.env() + " " +
                    std::to_string(header.grid_size()) + "x" + std::to_string(header.grid_size()) +
                    " episodes; this run is " + want + " " + std::to_string(env.size) + "x" +
                    std::to_string(env.size) + " (record demos for it with `rilo demos --env " +
                    want + " --size " + std::to_string(env.size) + "`)");
  }
  std::vector<Trajectory> demos;
  Trajectory t;
  while (reader.Next(&t)) {
    if (t.positions_size() >= 2) demos.push_back(t);
  }
  if (demos.empty()) {
    throw DataError("demo log " + path + " holds no trajectory with at least one action");
  }
  return demos;
}

struct Discriminator::Impl {
  Impl(const env::GridConfig& grid, const DiscriminatorConfig& config)
      : env(grid),
        encoder(grid),
        spec(encoder.spec()),
        net(NetworkConfigOf(encoder.spec(), config)),
        optimizer(net->parameters(), torch::optim::AdamOptions(config.learning_rate)) {}

  // Observations of every state of `t`, written at row `at` of maps [N, H, W] / features [N, F].
  void Write(const Trajectory& t, int64_t at, float* maps, float* features) {
    const env::GridMap map =
        env::DecodeCells(t.layout().width(), t.layout().height(), t.layout().cells());
    encoder.SetMap(map);
    const auto map_floats = static_cast<int64_t>(spec.map_floats());
    const int64_t f = spec.num_features;
    for (int i = 0; i < t.positions_size(); ++i) {
      const int cell = t.positions(i);
      encoder.Write(cell / map.width, cell % map.width, maps + (at + i) * map_floats,
                    features + (at + i) * f);
    }
  }

  // Embeddings of the states of all `trajectories`, in order.
  torch::Tensor Embed(const std::vector<const Trajectory*>& trajectories) {
    int64_t n = 0;
    for (const Trajectory* t : trajectories) n += t->positions_size();
    torch::Tensor maps = torch::zeros({n, spec.height, spec.width});
    torch::Tensor features = torch::zeros({n, spec.num_features});
    int64_t at = 0;
    for (const Trajectory* t : trajectories) {
      Write(*t, at, maps.data_ptr<float>(), features.data_ptr<float>());
      at += t->positions_size();
    }
    return net->Embed(maps, features);
  }

  env::GridConfig env;
  env::GridObservationEncoder encoder;
  env::ObservationSpec spec;
  DiscriminatorNetwork net;
  torch::optim::Adam optimizer;
};

namespace {

// Appends a trajectory's pairs to global index lists, offset by its first state's row.
void AppendPairs(const TrajectoryPairs& pairs, int64_t offset, std::vector<int64_t>* first,
                 std::vector<int64_t>* second) {
  for (const StatePair& p : pairs.pairs) {
    first->push_back(p.first == kZeroState ? -1 : offset + p.first);
    second->push_back(offset + p.second);
  }
}

torch::Tensor Indices(const std::vector<int64_t>& v) {
  return torch::tensor(torch::ArrayRef<int64_t>(v), torch::kInt64);
}

}  // namespace

Discriminator::Discriminator(const env::GridConfig& env, const DiscriminatorConfig& config,
                             std::vector<Trajectory> expert_demos)
    : config_(config), demos_(std::move(expert_demos)), rng_(DeriveSeed(config.seed, 0)) {
  ValidateDiscriminatorConfig(config_);
  if (demos_.empty()) throw InputError("the discriminator needs at least one expert demo");
  for (const Trajectory& t : demos_) CheckStates(t, env);
  torch::manual_seed(config_.seed);
  impl_ = std::make_unique<Impl>(env, config_);
}

Discriminator::~Discriminator() = default;

void Discriminator::CheckTrajectory(const Trajectory& t) const { CheckStates(t, impl_->env); }

ScoreMetrics Discriminator::ScoreAndTrain(std::vector<TrajectoryMessage>* batch) {
  ScoreMetrics metrics;
  for (const TrajectoryMessage& m : *batch) {
    if (m.trajectory().tau()) CheckTrajectory(m.trajectory());
  }
  std::vector<Trajectory*> learner;
  for (TrajectoryMessage& m : *batch) {
    Trajectory* t = m.mutable_trajectory();
    t->clear_imitation_rewards();
    if (!t->tau()) {
      ++metrics.passed;
      continue;
    }
    learner.push_back(t);
  }
  metrics.scored = static_cast<int64_t>(learner.size());
  if (learner.empty()) return metrics;

  // Learner trajectories first, then one sampled expert demo per learner trajectory.
  std::vector<const Trajectory*> all(learner.begin(), learner.end());
  for (size_t i = 0; i < learner.size(); ++i) {
    all.push_back(&demos_[rng_.Uniform(static_cast<uint32_t>(demos_.size()))]);
  }
  std::vector<TrajectoryPairs> pairs;
  std::vector<int64_t> first, second;
  int64_t offset = 0;
  size_t learner_pairs = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    pairs.push_back(BuildPairs(config_.method, all[i]->positions_size(), config_.pairs, rng_));
    AppendPairs(pairs.back(), offset, &first, &second);
    offset += all[i]->positions_size();
    if (i + 1 == learner.size()) learner_pairs = first.size();
  }

  impl_->net->train();
  const torch::Tensor embeddings = impl_->Embed(all);
  const torch::Tensor logits = impl_->net->PairLogits(embeddings, Indices(first), Indices(second));
  const auto n_learner = static_cast<int64_t>(learner_pairs);
  const int64_t n_expert = logits.size(0) - n_learner;
  const torch::Tensor learner_logits = logits.slice(0, 0, n_learner);
  const torch::Tensor expert_logits = logits.slice(0, n_learner);

  // Rewards from D before its update (Algorithm 1).
  const torch::Tensor learner_d = torch::sigmoid(learner_logits.detach()).to(torch::kFloat64);
  const double* d = learner_d.data_ptr<double>();
  std::vector<std::vector<double>> rewards;
  double mu_sum = 0, mu_sq = 0;
  int64_t steps = 0;
  size_t at = 0;
  for (size_t i = 0; i < learner.size(); ++i) {
    const size_t count = pairs[i].pairs.size();
    rewards.push_back(StepScores(config_.method, pairs[i], {d + at, count}));
    at += count;
    for (double mu : rewards.back()) {
      mu_sum += mu;
      mu_sq += mu * mu;
    }
    steps += static_cast<int64_t>(rewards.back().size());
  }
  metrics.offset = NormalizeRewards(config_.normalization, &rewards);
  double reward_sum = 0;
  for (size_t i = 0; i < learner.size(); ++i) {
    for (double r : rewards[i]) {
      learner[i]->add_imitation_rewards(static_cast<float>(r));
      reward_sum += r;
    }
  }
  if (steps > 0) {
    metrics.mean_mu = mu_sum / static_cast<double>(steps);
    metrics.stddev_mu = std::sqrt(
        std::max(0.0, mu_sq / static_cast<double>(steps) - metrics.mean_mu * metrics.mean_mu));
  }
  metrics.imitation_reward = reward_sum / static_cast<double>(learner.size());

  torch::Tensor loss = torch::zeros({});
  if (n_learner > 0) {
    loss = loss + torch::binary_cross_entropy_with_logits(learner_logits,
                                                          torch::zeros_like(learner_logits));
    metrics.learner_accuracy =
        (learner_logits.detach() < 0).to(torch::kFloat64).mean().item<double>();
  }
  if (n_expert > 0) {
    loss = loss +
           torch::binary_cross_entropy_with_logits(expert_logits, torch::ones_like(expert_logits));
    metrics.expert_accuracy =
        (expert_logits.detach() > 0).to(torch::kFloat64).mean().item<double>();
  }
  if (n_learner + n_expert > 0) {
    impl_->optimizer.zero_grad();
    loss.backward();
    impl_->optimizer.step();
    ++updates_;
  }
  metrics.loss = loss.item<double>();
  return metrics;
}

std::vector<double> Discriminator::PairProbabilities(const Trajectory& trajectory, Rng& rng) {
  CheckTrajectory(trajectory);
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const TrajectoryPairs pairs =
      BuildPairs(config_.method, trajectory.positions_size(), config_.pairs, rng);
  std::vector<int64_t> first, second;
  AppendPairs(pairs, 0, &first, &second);
  const torch::Tensor embeddings = impl_->Embed({&trajectory});
  const torch::Tensor p =
      torch::sigmoid(impl_->net->PairLogits(embeddings, Indices(first), Indices(second)))
          .to(torch::kFloat64)
          .contiguous();
  return {p.data_ptr<double>(), p.data_ptr<double>() + p.numel()};
}

std::string Discriminator::SaveCheckpoint() const {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive net;
  impl_->net->save(net);
  archive.write("discriminator", net);
  torch::serialize::OutputArchive optimizer;
  impl_->optimizer.save(optimizer);
  archive.write("optimizer", optimizer);
  archive.write("updates", torch::tensor({updates_}, torch::kInt64));
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

void Discriminator::LoadCheckpoint(const std::string& bytes) {
  try {
    torch::serialize::InputArchive archive;
    std::istringstream in(bytes);
    archive.load_from(in);
    torch::serialize::InputArchive net;
    archive.read("discriminator", net);
    DiscriminatorNetwork loaded(impl_->net->config());
    loaded->load(net);
    torch::serialize::InputArchive optimizer;
    archive.read("optimizer", optimizer);
    model::CopyParametersChecked(*loaded, impl_->net.get(), "discriminator checkpoint");
    impl_->optimizer.load(optimizer);
    torch::Tensor updates;
    archive.read("updates", updates);
    updates_ = updates.item<int64_t>();
  } catch (const c10::Error& e) {
    throw InputError(std::string("discriminator checkpoint does not load: ") +
                     e.what_without_backtrace());
  }
  // The pair and demo draws continue from a stream of their own for this point.
  rng_.Seed(DeriveSeed(config_.seed, static_cast<uint64_t>(updates_) + 1));
}

}  // namespace rilo::discriminator
