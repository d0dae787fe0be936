// The encoder's 3x3 convolution (stride 1, zero padding 1, float32) as one autograd op with a
// hand-written kernel. oneDNN runs these small convolutions (13x13 maps, 16 channels) well
// below the core's FMA peak (docs/performance.md, "Where a training step's time goes").
//
// The kernel keeps the layout NCHW and puts map positions in the vector lanes: each sample's
// channels are copied into zero-bordered planes in cache, and in a plane's flat index every
// tap of the 3x3 is one constant offset, so the convolution is, per input channel and tap, a
// shifted input vector times a broadcast weight, added into a block of output channels by
// positions held in registers. The border columns are computed and discarded, so there is no
// edge case in the inner loop. The input gradient is the same kernel on the output gradient
// with the weights transposed and the taps mirrored; the weight gradient accumulates
// lane-wise products of the output gradient and the shifted input. Tested against LibTorch's
// conv2d and its gradients in conv3x3_test.cc. It runs on the calling thread (every role
// computes on one intra-op thread), in the widest of AVX-512, AVX2 and SSE2 the CPU has.
//
// Where the kernel does not apply (another dtype or device, another shape, or a width where
// oneDNN is faster: SetConv3x3Kernel) Conv3x3 is torch::conv2d.
#ifndef RILO_MODEL_CONV3X3_H_
#define RILO_MODEL_CONV3X3_H_

#include <torch/torch.h>

namespace rilo::model {

// x [N, Cin, H, W], weight [Cout, Cin, 3, 3], bias [Cout] -> [N, Cout, H, W].
torch::Tensor Conv3x3(const torch::Tensor& x, const torch::Tensor& weight,
                      const torch::Tensor& bias);

// Whether Conv3x3 would use the hand-written kernel for these operands.
bool Conv3x3KernelApplies(const torch::Tensor& x, const torch::Tensor& weight,
                          const torch::Tensor& bias);

// Which code Conv3x3 runs, process-wide; anything but the default is for benchmarks and tests
// that compare them in one process. kDefault: the kernel up to 12 output channels, where it is
// measured faster than LibTorch's oneDNN convolution, and torch::conv2d above (conv3x3.cc has
// the figures); kLibTorch: torch::conv2d everywhere; kKernel: the kernel at every width, in
// the widest instruction set the CPU has; kAvx2, kBaseline (SSE2): those versions of it.
// A process starts with RILO_CONV3X3 from its environment: default, libtorch or kernel (any
// other value: an error naming those, exit status 2); unset, kDefault.
enum class Conv3x3Kernel { kDefault, kLibTorch, kKernel, kAvx2, kBaseline };
// false (and no change) where the CPU lacks the kernel's instructions.
bool SetConv3x3Kernel(Conv3x3Kernel kernel);

}  // namespace rilo::model

#endif  // RILO_MODEL_CONV3X3_H_
