// The encoder's residual step, out = relu(x + GroupNorm(y)), as one autograd op with a
// hand-written kernel: LibTorch runs it as four ops (group norm, add, relu, and their
// backward), each a pass over activations that do not fit the core's cache at the learner's
// batch (640 states x 16 channels x 13 x 13 floats = 6.9 MB a tensor). Here the forward reads y
// twice (statistics, then output) and x once; the backward reads its inputs twice.
// The kernel runs on the calling thread (every role computes on one intra-op thread).
//
// y may be float32 or bfloat16 (the output of a bf16 convolution); x, gamma and beta are
// float32. With `bf16_copy` the op also returns out as bfloat16, the next bf16 convolution's
// input, so that no separate conversion pass is needed; the gradients of both outputs are
// summed in the backward. Tested against LibTorch's composite in residual_norm_relu_test.cc.
// Thread safety: pure.
#ifndef RILO_MODEL_RESIDUAL_NORM_RELU_H_
#define RILO_MODEL_RESIDUAL_NORM_RELU_H_

#include <torch/torch.h>

#include <vector>

namespace rilo::model {

// x, y: [N, C, H, W]; gamma, beta: [C]; C divisible by groups. Returns {out} or, with
// bf16_copy, {out, out as bfloat16}.
std::vector<torch::Tensor> ResidualNormRelu(const torch::Tensor& x, const torch::Tensor& y,
                                            const torch::Tensor& gamma, const torch::Tensor& beta,
                                            int64_t groups, double eps, bool bf16_copy);

}  // namespace rilo::model

#endif  // RILO_MODEL_RESIDUAL_NORM_RELU_H_
