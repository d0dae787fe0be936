#include "model/weights.h"

#include <cstring>
#include <string>
#include <vector>

#include "common/error.h"

namespace rilo::model {
namespace {

std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(const torch::nn::Module& module) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : module.named_parameters(/*recurse=*/true))
    out.emplace_back(p.key(), p.value());
  for (const auto& b : module.named_buffers(/*recurse=*/true)) out.emplace_back(b.key(), b.value());
  return out;
}

std::string ShapeString(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// The message's names and tensors (PolicyUpdate and DiscriminatorUpdate have both fields).
template <typename Update>
void SaveWeightsTo(const torch::nn::Module& module, Update* update) {
  update->clear_names();
  update->clear_tensors();
  for (const auto& [name, value] : NamedTensors(module)) {
    const torch::Tensor t = value.detach().to(torch::kFloat32).contiguous();
    update->add_names(name);
    Tensor* out = update->add_tensors();
    out->set_dtype(Tensor::DTYPE_FLOAT32);
    for (int64_t d : t.sizes()) out->add_shape(d);
    out->set_data(t.data_ptr(), static_cast<size_t>(t.numel()) * sizeof(float));
  }
}

template <typename Update>
void LoadWeightsFrom(const Update& update, const std::string& what, torch::nn::Module* module) {
  const auto named = NamedTensors(*module);
  if (update.names_size() != update.tensors_size()) {
    throw InputError(what + " has " + std::to_string(update.names_size()) + " names for " +
                     std::to_string(update.tensors_size()) + " tensors");
  }
  if (static_cast<size_t>(update.names_size()) != named.size()) {
    throw InputError(what + " has " + std::to_string(update.names_size()) +
                     " tensors, the network " + std::to_string(named.size()));
  }
  // Check everything before changing anything.
  for (size_t i = 0; i < named.size(); ++i) {
    const std::string& name = named[i].first;
    const Tensor& t = update.tensors(static_cast<int>(i));
    if (update.names(static_cast<int>(i)) != name) {
      throw InputError(what + " tensor " + std::to_string(i) + " is '" +
                       update.names(static_cast<int>(i)) + "', the network expects '" + name + "'");
    }
    const std::vector<int64_t> want = named[i].second.sizes().vec();
    const std::vector<int64_t> got(t.shape().begin(), t.shape().end());
    if (t.dtype() != Tensor::DTYPE_FLOAT32 || got != want ||
        t.data().size() != static_cast<size_t>(named[i].second.numel()) * sizeof(float)) {
      throw InputError(what + " tensor '" + name + "' is " + ShapeString(got) +
                       ", the network expects float32 " + ShapeString(want));
    }
  }
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < named.size(); ++i) {
    const Tensor& t = update.tensors(static_cast<int>(i));
    const torch::Tensor source = torch::from_blob(const_cast<char*>(t.data().data()),
                                                  named[i].second.sizes(), torch::kFloat32);
    if (!torch::isfinite(source).all().item<bool>()) {
      throw InputError(what + " tensor '" + named[i].first + "' holds NaN or infinity");
    }
  }
  for (size_t i = 0; i < named.size(); ++i) {
    const Tensor& t = update.tensors(static_cast<int>(i));
    torch::Tensor target = named[i].second;
    std::memcpy(target.data_ptr(), t.data().data(), t.data().size());
  }
}

}  // namespace

void SaveWeights(const torch::nn::Module& module, PolicyUpdate* update) {
  SaveWeightsTo(module, update);
}
void SaveWeights(const torch::nn::Module& module, DiscriminatorUpdate* update) {
  SaveWeightsTo(module, update);
}
void LoadWeights(const PolicyUpdate& update, torch::nn::Module* module) {
  LoadWeightsFrom(update, "policy update", module);
}
void LoadWeights(const DiscriminatorUpdate& update, torch::nn::Module* module) {
  LoadWeightsFrom(update, "discriminator update", module);
}

void CopyParametersChecked(const torch::nn::Module& from, torch::nn::Module* to,
                           const std::string& what) {
  const auto got = from.named_parameters();
  for (const auto& p : to->named_parameters()) {
    const torch::Tensor* q = got.find(p.key());
    if (q == nullptr || q->sizes() != p.value().sizes()) {
      throw InputError(what + " parameter '" + p.key() + "' is missing or of another shape");
    }
  }
  torch::NoGradGuard no_grad;
  for (auto& p : to->named_parameters()) p.value().copy_(*got.find(p.key()));
}

}  // namespace rilo::model
