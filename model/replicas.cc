#include "model/replicas.h"

#include "common/check.h"

namespace rilo::model {

void CopyParameters(const torch::nn::Module& master, torch::nn::Module& replica) {
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> from = master.parameters();
  const std::vector<torch::Tensor> to = replica.parameters();
  RILO_CHECK_EQ(from.size(), to.size());
  for (size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i]);
}

void AddGradients(const torch::nn::Module& replica, torch::nn::Module& master) {
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> from = replica.parameters();
  std::vector<torch::Tensor> to = master.parameters();
  RILO_CHECK_EQ(from.size(), to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    const torch::Tensor& g = from[i].grad();
    if (!g.defined()) continue;
    if (to[i].grad().defined()) {
      to[i].mutable_grad().add_(g);
    } else {
      to[i].mutable_grad() = g.clone();
    }
  }
}

}  // namespace rilo::model
