// Policy weights in and out of PolicyUpdate messages: every named parameter and buffer of a
// module as a float32 Tensor message, in registration order. Loading checks names and shapes
// against the receiving module and refuses a mismatch (a learner and an actor built from
// different configs) without touching the module. Thread safety: the module must not be in
// use by another thread during either call.
#ifndef RILO_MODEL_WEIGHTS_H_
#define RILO_MODEL_WEIGHTS_H_

#include <torch/torch.h>

#include <string>

#include "rilo/messages.pb.h"

namespace rilo::model {

// Fills update's names and tensors (version and success rate are the caller's). The same for
// the discriminator's weights (DiscriminatorUpdate).
void SaveWeights(const torch::nn::Module& module, PolicyUpdate* update);
void SaveWeights(const torch::nn::Module& module, DiscriminatorUpdate* update);

// Copies the update's tensors into the module. Throws InputError naming the first parameter
// that is missing, extra, of another shape or not float32, or holds NaN / infinity.
void LoadWeights(const PolicyUpdate& update, torch::nn::Module* module);
void LoadWeights(const DiscriminatorUpdate& update, torch::nn::Module* module);

// Copies every parameter of `from` into the same-named parameter of `to` (checkpoint loading:
// `from` is a fresh module that a checkpoint was read into, since Module::load would take
// tensors of another shape silently). Throws InputError naming `what` and the first parameter
// that is missing or of another shape, before anything is copied.
void CopyParametersChecked(const torch::nn::Module& from, torch::nn::Module* to,
                           const std::string& what);

}  // namespace rilo::model

#endif  // RILO_MODEL_WEIGHTS_H_
