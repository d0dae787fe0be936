#include "discriminator_service/discriminator_network.h"

#include <gtest/gtest.h>

#include <torch/torch.h>

#include <string>

namespace rilo::discriminator {
namespace {

DiscriminatorNetworkConfig SmallNetwork() {
  DiscriminatorNetworkConfig c;
  c.encoder.height = 5;
  c.encoder.width = 5;
  c.encoder.num_features = 2;
  c.encoder.conv_layers = 2;
  c.encoder.channels = 4;
  c.encoder.norm_groups = 2;
  c.hidden = 16;
  return c;
}

torch::Tensor Parameter(DiscriminatorNetworkImpl& d, const std::string& name) {
  for (const auto& p : d.named_parameters()) {
    if (p.key() == name) return p.value();
  }
  ADD_FAILURE() << "no parameter " << name;
  return {};
}

// D's pair layer as appendix B states it: FC(hidden) + ReLU on the embeddings' difference,
// then FC(1); index -1 is the zero embedding.
torch::Tensor PairLogitsAsWritten(DiscriminatorNetworkImpl& d, const torch::Tensor& embeddings,
                                  const std::vector<int64_t>& first,
                                  const std::vector<int64_t>& second) {
  const auto at = [&](int64_t i) {
    return i < 0 ? torch::zeros({embeddings.size(1)}) : embeddings[i];
  };
  std::vector<torch::Tensor> logits;
  for (size_t k = 0; k < first.size(); ++k) {
    const torch::Tensor h = torch::relu(torch::nn::functional::linear(
        at(first[k]) - at(second[k]), Parameter(d, "pair1.weight"), Parameter(d, "pair1.bias")));
    logits.push_back(
        torch::nn::functional::linear(h, Parameter(d, "pair2.weight"), Parameter(d, "pair2.bias")));
  }
  return torch::cat(logits);
}

TEST(DiscriminatorNetworkTest, PairLogitsAreThePairLayerOnTheEmbeddingsDifference) {
  torch::manual_seed(3);
  DiscriminatorNetwork d(SmallNetwork());
  // Biases away from zero, so a pair layer that drops or doubles one is caught.
  {
    torch::NoGradGuard no_grad;
    // (rand, not uniform_: GCC 12 with the sanitizers warns inside uniform_'s optional
    // generator, maybe-uninitialized, and -Werror stops the build.)
    torch::Tensor bias = Parameter(*d, "pair1.bias");
    bias.copy_(torch::rand(bias.sizes()) - 0.5);
    Parameter(*d, "pair2.bias").fill_(0.3);
  }
  const torch::Tensor embeddings = torch::randn({4, 16}).requires_grad_(true);
  // Every kind of pair: both ways round, a state with itself, and with the zero state.
  const std::vector<int64_t> first = {0, 1, 2, 3, 2, -1, 0};
  const std::vector<int64_t> second = {1, 0, 2, -1, 3, 1, 3};
  const torch::Tensor got = d->PairLogits(embeddings, torch::tensor(first), torch::tensor(second));
  const torch::Tensor want = PairLogitsAsWritten(*d, embeddings, first, second);
  ASSERT_EQ(got.sizes(), want.sizes());
  EXPECT_TRUE(torch::allclose(got, want, 1e-5, 1e-6)) << got << "\n" << want;

  // The same gradients, for the embeddings and for the pair layer's weights and biases.
  const torch::Tensor weights = torch::randn({static_cast<int64_t>(first.size())});
  const auto gradients = [&](const torch::Tensor& logits) {
    const std::vector<torch::Tensor> inputs = {
        embeddings, Parameter(*d, "pair1.weight"), Parameter(*d, "pair1.bias"),
        Parameter(*d, "pair2.weight"), Parameter(*d, "pair2.bias")};
    return torch::autograd::grad({(logits * weights).sum()}, inputs);
  };
  const std::vector<torch::Tensor> g = gradients(got), w = gradients(want);
  for (size_t i = 0; i < g.size(); ++i) {
    EXPECT_TRUE(torch::allclose(g[i], w[i], 1e-5, 1e-6)) << "input " << i;
  }
}

}  // namespace
}  // namespace rilo::discriminator
