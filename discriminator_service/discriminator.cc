#include "discriminator_service/discriminator.h"

#include <torch/torch.h>

#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "common/shard_pool.h"
#include "discriminator_service/discriminator_network.h"
#include "model/fused_adam.h"
#include "model/replicas.h"
#include "model/weights.h"
#include "trajectory_log/state_record.h"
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
  c.encoder.encoder = config.encoder;
  c.encoder.in_channels = spec.channels;
  c.encoder.precision = config.precision;
  c.hidden = config.hidden;
  return c;
}

// Checks what scoring relies on, by the environment's codec: the states fit the run's env.
void CheckStates(const Trajectory& t, const env::ObservationCodec& codec) {
  codec.Check(trajlog::StateRecordOf(t));
}

}  // namespace

std::vector<Trajectory> LoadExpertDemos(const std::string& path, const env::EnvConfig& env) {
  trajlog::TrajectoryLogReader reader = trajlog::TrajectoryLogReader::OpenFile(path);
  const LogHeader& header = reader.header();
  const std::string want = env::EnvName(env);
  const env::GridConfig* grid = env::GridOf(env);
  if (header.env() != want || (grid && header.grid_size() != grid->size)) {
    auto side = [](int n) { return " " + std::to_string(n) + "x" + std::to_string(n); };
    const bool log_is_grid = header.env() != "doom-myway";
    throw DataError("demo log " + path + " holds " + header.env() +
                    (log_is_grid ? side(header.grid_size()) : "") + " episodes; this run is " +
                    want + (grid ? side(grid->size) : "") +
                    " (record demos for it with `rilo demos --env " + want +
                    (grid ? " --size " + std::to_string(grid->size) : "") + "`)");
  }
  std::vector<Trajectory> demos;
  Trajectory t;
  while (reader.Next(&t)) {
    if (trajlog::StateCount(t) >= 2) demos.push_back(t);
  }
  if (demos.empty()) {
    throw DataError("demo log " + path + " holds no trajectory with at least one action");
  }
  return demos;
}

namespace {

// Trajectories whose states D embeds together, and their pairs as global row indices (a
// trajectory's pair indices offset by its first state's row; kZeroState stays -1).
class PairBatch {
 public:
  void Add(const Trajectory* t, const TrajectoryPairs& pairs) {
    for (const StatePair& p : pairs.pairs) {
      first_.push_back(p.first == kZeroState ? -1 : rows_ + p.first);
      second_.push_back(rows_ + p.second);
    }
    trajectories_.push_back(t);
    rows_ += trajlog::StateCount(*t);
  }
  bool empty() const { return trajectories_.empty(); }
  int64_t num_pairs() const { return static_cast<int64_t>(first_.size()); }
  int64_t rows() const { return rows_; }
  const std::vector<const Trajectory*>& trajectories() const { return trajectories_; }
  torch::Tensor first() const { return Indices(first_); }
  torch::Tensor second() const { return Indices(second_); }

 private:
  static torch::Tensor Indices(const std::vector<int64_t>& v) {
    return torch::tensor(torch::ArrayRef<int64_t>(v), torch::kInt64);
  }
  std::vector<const Trajectory*> trajectories_;
  std::vector<int64_t> first_, second_;
  int64_t rows_ = 0;
};

// One shard's share of an update: its trained learner episodes and expert demos, the learner
// episodes it only scores, and what its pass returned (detached).
struct ShardPart {
  PairBatch trained;  // trained learner episodes first, then expert demos
  int64_t learner_pairs = 0;
  PairBatch scored_only;
  torch::Tensor learner_logits, expert_logits, other_logits, loss;
};

// `shards` + 1 bounds splitting `trajectories` into runs of about equal state counts (empty
// runs at the end where there are fewer trajectories than shards).
std::vector<int64_t> ShardBounds(const std::vector<const Trajectory*>& trajectories, int shards) {
  std::vector<int64_t> lengths;
  for (const Trajectory* t : trajectories) lengths.push_back(trajlog::StateCount(*t));
  std::vector<int64_t> bounds =
      lengths.empty() ? std::vector<int64_t>{0} : ShardColumns(lengths, shards);
  bounds.resize(static_cast<size_t>(shards) + 1, bounds.back());
  return bounds;
}

// The shards' tensors of `field`, in shard order (an empty float tensor when none has one).
torch::Tensor Concatenated(const std::vector<ShardPart>& parts, torch::Tensor ShardPart::*field) {
  std::vector<torch::Tensor> pieces;
  for (const ShardPart& part : parts) {
    if ((part.*field).defined()) pieces.push_back(part.*field);
  }
  return pieces.empty() ? torch::zeros({0}) : torch::cat(pieces);
}

}  // namespace

struct Discriminator::Impl {
  Impl(const env::EnvConfig& env, const DiscriminatorConfig& config)
      : codec(env::MakeObservationCodec(env::ValidateEnvConfig(env))),
        encoder(config.encoder),
        spec(codec->spec()),
        net(NetworkConfigOf(spec, config)),
        optimizer(net->parameters(), torch::optim::AdamOptions(config.learning_rate)),
        pool(config.compute_threads, "rilo-disc") {
    for (int s = 1; s < config.compute_threads; ++s) {
      replicas.emplace_back(NetworkConfigOf(spec, config));
      shard_codecs.push_back(env::MakeObservationCodec(env::ValidateEnvConfig(env)));
    }
  }

  // Shard 0 computes on the master, shard s > 0 on replica s - 1, each with its own codec.
  DiscriminatorNetworkImpl& NetOf(int shard) {
    return shard == 0 ? *net : *replicas[static_cast<size_t>(shard - 1)];
  }
  env::ObservationCodec& ObservationsOf(int shard) {
    return shard == 0 ? *codec : *shard_codecs[static_cast<size_t>(shard - 1)];
  }

  // Observations of every state of `t`, written at row `at` of maps [N, H, W] / features [N, F].
  void Write(const Trajectory& t, int64_t at, float* maps, float* features,
             env::ObservationCodec& observations) {
    const int states = observations.Begin(trajlog::StateRecordOf(t));
    const auto map_floats = static_cast<int64_t>(spec.map_floats());
    const int64_t f = spec.num_features;
    for (int i = 0; i < states; ++i) {
      observations.Write(i, maps + (at + i) * map_floats, features + (at + i) * f);
    }
  }

  // `d`'s logits for the pairs of `batch`, in order (each state embedded once). Each shard
  // thread encodes with a codec of its own (a codec's trajectory is per call).
  torch::Tensor Logits(DiscriminatorNetworkImpl& d, const PairBatch& batch,
                       env::ObservationCodec& observations) {
    const int64_t n = batch.rows();
    torch::Tensor maps =
        encoder == model::Encoder::kPixels
            ? torch::zeros({n, int64_t{spec.channels}, int64_t{spec.height}, int64_t{spec.width}})
            : torch::zeros({n, int64_t{spec.height}, int64_t{spec.width}});
    torch::Tensor features = torch::zeros({n, spec.num_features});
    int64_t at = 0;
    for (const Trajectory* t : batch.trajectories()) {
      Write(*t, at, maps.data_ptr<float>(), features.data_ptr<float>(), observations);
      at += trajlog::StateCount(*t);
    }
    return d.PairLogits(d.Embed(maps, features), batch.first(), batch.second());
  }

  std::unique_ptr<env::ObservationCodec> codec;  // D never sees tau
  model::Encoder encoder;
  env::ObservationSpec spec;
  DiscriminatorNetwork net;
  model::FusedAdam optimizer;
  std::vector<DiscriminatorNetwork> replicas;  // shards 1 ...: copies taken at each update
  std::vector<std::unique_ptr<env::ObservationCodec>> shard_codecs;
  ShardPool pool;
};

Discriminator::Discriminator(const env::EnvConfig& env, const DiscriminatorConfig& config,
                             std::vector<Trajectory> expert_demos)
    : config_(config), demos_(std::move(expert_demos)), rng_(DeriveSeed(config.seed, 0)) {
  ValidateDiscriminatorConfig(config_);
  if (demos_.empty()) throw InputError("the discriminator needs at least one expert demo");
  torch::manual_seed(config_.seed);
  impl_ = std::make_unique<Impl>(env, config_);
  for (const Trajectory& t : demos_) CheckStates(t, *impl_->codec);
}

Discriminator::Discriminator(const env::EnvConfig& env, const DiscriminatorConfig& config,
                             ScoringOnly)
    : config_(config), rng_(DeriveSeed(config.seed, 0)) {
  ValidateDiscriminatorConfig(config_);
  impl_ = std::make_unique<Impl>(env, config_);
}

std::unique_ptr<Discriminator> Discriminator::ForScoring(const env::EnvConfig& env,
                                                         const DiscriminatorConfig& config) {
  return std::unique_ptr<Discriminator>(new Discriminator(env, config, ScoringOnly{}));
}

Discriminator::~Discriminator() = default;

void Discriminator::CheckTrajectory(const Trajectory& t) const { CheckStates(t, *impl_->codec); }

ScoreMetrics Discriminator::ScoreAndTrain(std::vector<TrajectoryMessage>* batch) {
  return Update(batch, /*score=*/true, /*train=*/true);
}

ScoreMetrics Discriminator::Score(std::vector<TrajectoryMessage>* batch) {
  return Update(batch, /*score=*/true, /*train=*/false);
}

ScoreMetrics Discriminator::Train(std::vector<TrajectoryMessage>* batch) {
  if (demos_.empty()) throw InputError("a discriminator made for scoring only cannot train");
  return Update(batch, /*score=*/false, /*train=*/true);
}

ScoreMetrics Discriminator::Update(std::vector<TrajectoryMessage>* batch, bool score, bool train) {
  ScoreMetrics metrics;
  for (const TrajectoryMessage& m : *batch) {
    if (m.trajectory().tau()) CheckTrajectory(m.trajectory());
  }
  std::vector<Trajectory*> learner;
  for (TrajectoryMessage& m : *batch) {
    Trajectory* t = m.mutable_trajectory();
    if (score) t->clear_imitation_rewards();
    if (!t->tau()) {
      ++metrics.passed;
      continue;
    }
    learner.push_back(t);
  }
  if (learner.empty()) return metrics;
  // One batch of every train_every that D is offered to train on trains it; the others are
  // scored with D as it is (or, offered to Train alone, left as they are).
  if (train) {
    train = offered_ % config_.train_every == 0;
    ++offered_;
    if (!train && !score) return metrics;
  }

  // The learner episodes D trains on: all of them, a random minibatch of train_episodes, or
  // none (scoring only). Training only, the others are not looked at.
  std::vector<bool> trains(learner.size(), train);
  size_t train_count = train ? learner.size() : 0;
  const auto minibatch = static_cast<size_t>(config_.train_episodes);
  if (train && minibatch > 0 && minibatch < learner.size()) {
    const size_t all = learner.size();
    train_count = minibatch;
    trains.assign(all, false);
    std::vector<size_t> order(all);
    for (size_t i = 0; i < all; ++i) order[i] = i;
    for (size_t i = 0; i < train_count; ++i) {  // the first train_count of a random shuffle
      std::swap(order[i], order[i + rng_.Uniform(static_cast<uint32_t>(all - i))]);
      trains[order[i]] = true;
    }
    if (!score) {
      std::vector<Trajectory*> trained;
      for (size_t i = 0; i < all; ++i) {
        if (trains[i]) trained.push_back(learner[i]);
      }
      learner = std::move(trained);
      trains.assign(learner.size(), true);
    }
  }
  const size_t n = learner.size();
  metrics.scored = score ? static_cast<int64_t>(n) : 0;
  metrics.trained = static_cast<int64_t>(train_count);
  // One sampled expert demo per trained learner episode; then every episode's pairs.
  std::vector<const Trajectory*> experts;
  for (size_t i = 0; i < train_count; ++i) {
    experts.push_back(&demos_[rng_.Uniform(static_cast<uint32_t>(demos_.size()))]);
  }
  std::vector<TrajectoryPairs> learner_pairs, expert_pairs;
  for (const Trajectory* t : learner) {
    learner_pairs.push_back(
        BuildPairs(config_.method, trajlog::StateCount(*t), config_.pairs, rng_));
  }
  for (const Trajectory* t : experts) {
    expert_pairs.push_back(
        BuildPairs(config_.method, trajlog::StateCount(*t), config_.pairs, rng_));
  }

  // D's logits before its update (Algorithm 1), in shards of about equal state counts. The
  // trained group (trained learner episodes, then the expert demos) keeps its graph for the
  // update; the other learner episodes are scored without one. Each side's loss is its mean
  // BCE over the whole batch's pairs, so the shards' gradients sum to the one-thread update's.
  std::vector<const Trajectory*> trained_learner, other_learner;
  std::vector<const TrajectoryPairs*> trained_pairs, other_pairs;
  for (size_t i = 0; i < n; ++i) {
    (trains[i] ? trained_learner : other_learner).push_back(learner[i]);
    (trains[i] ? trained_pairs : other_pairs).push_back(&learner_pairs[i]);
  }
  int64_t n_learner = 0, n_expert = 0;
  for (const TrajectoryPairs* p : trained_pairs) n_learner += static_cast<int64_t>(p->pairs.size());
  for (const TrajectoryPairs& p : expert_pairs) n_expert += static_cast<int64_t>(p.pairs.size());
  const int shards = impl_->pool.shards();
  const std::vector<int64_t> learner_bounds = ShardBounds(trained_learner, shards);
  const std::vector<int64_t> expert_bounds = ShardBounds(experts, shards);
  const std::vector<int64_t> other_bounds = ShardBounds(other_learner, shards);
  std::vector<ShardPart> parts(static_cast<size_t>(shards));
  for (int sh = 0; sh < shards; ++sh) {
    ShardPart& part = parts[static_cast<size_t>(sh)];
    const auto range = [sh](const std::vector<int64_t>& bounds) {
      return std::pair{static_cast<size_t>(bounds[static_cast<size_t>(sh)]),
                       static_cast<size_t>(bounds[static_cast<size_t>(sh) + 1])};
    };
    for (auto [k, end] = range(learner_bounds); k < end; ++k) {
      part.trained.Add(trained_learner[k], *trained_pairs[k]);
    }
    part.learner_pairs = part.trained.num_pairs();
    for (auto [k, end] = range(expert_bounds); k < end; ++k) {
      part.trained.Add(experts[k], expert_pairs[k]);
    }
    for (auto [k, end] = range(other_bounds); k < end; ++k) {
      part.scored_only.Add(other_learner[k], *other_pairs[k]);
    }
  }
  impl_->optimizer.zero_grad();
  for (int r = 1; r < shards; ++r) model::CopyParameters(*impl_->net, impl_->NetOf(r));
  impl_->pool.Run([&](int sh) {
    ShardPart& part = parts[static_cast<size_t>(sh)];
    DiscriminatorNetworkImpl& d = impl_->NetOf(sh);
    env::ObservationCodec& observations = impl_->ObservationsOf(sh);
    d.train();
    if (!part.scored_only.empty()) {
      torch::NoGradGuard no_grad;
      part.other_logits = impl_->Logits(d, part.scored_only, observations);
    }
    if (part.trained.empty()) return;
    const torch::Tensor logits = impl_->Logits(d, part.trained, observations);
    const torch::Tensor l = logits.slice(0, 0, part.learner_pairs);
    const torch::Tensor e = logits.slice(0, part.learner_pairs);
    torch::Tensor loss = torch::zeros({});
    const auto sum = torch::Reduction::Sum;
    if (l.numel() > 0) {
      loss = loss + torch::binary_cross_entropy_with_logits(l, torch::zeros_like(l), {}, {}, sum) /
                        static_cast<double>(n_learner);
    }
    if (e.numel() > 0) {
      loss = loss + torch::binary_cross_entropy_with_logits(e, torch::ones_like(e), {}, {}, sum) /
                        static_cast<double>(n_expert);
    }
    if (sh > 0) d.zero_grad();
    if (loss.requires_grad()) loss.backward();
    part.loss = loss.detach();
    part.learner_logits = l.detach();
    part.expert_logits = e.detach();
  });
  const torch::Tensor learner_logits = Concatenated(parts, &ShardPart::learner_logits);
  const torch::Tensor expert_logits = Concatenated(parts, &ShardPart::expert_logits);
  const torch::Tensor other_logits = Concatenated(parts, &ShardPart::other_logits);

  const torch::Tensor trained_d = torch::sigmoid(learner_logits).to(torch::kFloat64);
  const double* d_trained = trained_d.data_ptr<double>();
  const torch::Tensor other_d = torch::sigmoid(other_logits).to(torch::kFloat64);
  const double* d_other = other_d.data_ptr<double>();
  const int64_t learner_below =
      (learner_logits < 0).sum().item<int64_t>() + (other_logits < 0).sum().item<int64_t>();
  std::vector<std::vector<double>> rewards;
  double mu_sum = 0, mu_sq = 0;
  int64_t steps = 0, learner_scored_pairs = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t count = learner_pairs[i].pairs.size();
    const double*& d = trains[i] ? d_trained : d_other;
    rewards.push_back(StepScores(config_.method, learner_pairs[i], {d, count}));
    d += count;
    learner_scored_pairs += static_cast<int64_t>(count);
    for (double mu : rewards.back()) {
      mu_sum += mu;
      mu_sq += mu * mu;
    }
    steps += static_cast<int64_t>(rewards.back().size());
  }
  metrics.offset = NormalizeRewards(config_.normalization, &rewards);
  double reward_sum = 0;
  for (size_t i = 0; i < n; ++i) {
    for (double r : rewards[i]) {
      if (score) learner[i]->add_imitation_rewards(static_cast<float>(r));
      reward_sum += r;
    }
  }
  if (steps > 0) {
    metrics.mean_mu = mu_sum / static_cast<double>(steps);
    metrics.stddev_mu = std::sqrt(
        std::max(0.0, mu_sq / static_cast<double>(steps) - metrics.mean_mu * metrics.mean_mu));
  }
  metrics.imitation_reward = reward_sum / static_cast<double>(n);
  if (learner_scored_pairs > 0) {
    metrics.learner_accuracy =
        static_cast<double>(learner_below) / static_cast<double>(learner_scored_pairs);
  }

  if (n_expert > 0) {
    metrics.expert_accuracy = (expert_logits > 0).to(torch::kFloat64).mean().item<double>();
  }
  double loss = 0;
  for (int sh = 0; sh < shards; ++sh) {
    const ShardPart& part = parts[static_cast<size_t>(sh)];
    if (!part.loss.defined()) continue;
    loss += part.loss.item<double>();
    if (sh > 0) model::AddGradients(impl_->NetOf(sh), *impl_->net);
  }
  if (n_learner + n_expert > 0) {
    impl_->optimizer.step();
    ++updates_;
  }
  metrics.loss = loss;
  return metrics;
}

std::vector<double> Discriminator::PairProbabilities(const Trajectory& trajectory, Rng& rng) {
  CheckTrajectory(trajectory);
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const TrajectoryPairs pairs =
      BuildPairs(config_.method, trajlog::StateCount(trajectory), config_.pairs, rng);
  PairBatch one;
  one.Add(&trajectory, pairs);
  const torch::Tensor p = torch::sigmoid(impl_->Logits(*impl_->net, one, *impl_->codec))
                              .to(torch::kFloat64)
                              .contiguous();
  return {p.data_ptr<double>(), p.data_ptr<double>() + p.numel()};
}

void Discriminator::WriteUpdate(DiscriminatorUpdate* update) const {
  update->set_version(updates_);
  model::SaveWeights(*impl_->net, update);
}

void Discriminator::ApplyUpdate(const DiscriminatorUpdate& update) {
  if (update.version() < 0) {
    throw InputError("discriminator update version " + std::to_string(update.version()) +
                     " is negative");
  }
  model::LoadWeights(update, impl_->net.get());
  updates_ = update.version();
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
  archive.write("offered", torch::tensor({offered_}, torch::kInt64));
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
    // Checkpoints from before train_every have no count of batches offered: D had trained on
    // every one of them.
    torch::Tensor offered;
    offered_ = archive.try_read("offered", offered) ? offered.item<int64_t>() : updates_;
  } catch (const c10::Error& e) {
    throw InputError(std::string("discriminator checkpoint does not load: ") +
                     e.what_without_backtrace());
  }
  // The pair and demo draws continue from a stream of their own for this point.
  rng_.Seed(DeriveSeed(config_.seed, static_cast<uint64_t>(updates_) + 1));
}

}  // namespace rilo::discriminator
