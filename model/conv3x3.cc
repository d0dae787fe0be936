#include "model/conv3x3.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "common/check.h"

namespace rilo::model {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// L floats as one value: GCC's vector extension, which the compiler maps onto the target's
// registers. Spelled per width: GCC drops the attribute from a dependent alias.
typedef float Vec16 __attribute__((vector_size(16 * sizeof(float))));
typedef float Vec8 __attribute__((vector_size(8 * sizeof(float))));
typedef float Vec4 __attribute__((vector_size(4 * sizeof(float))));

// Vectors pass by value only between always_inline helpers, inside one target's function, so
// the ABI GCC warns about (vector returns under the baseline target) never crosses a call.
#pragma GCC diagnostic ignored "-Wpsabi"

template <typename V>
constexpr int kLanes = sizeof(V) / sizeof(float);

template <typename V>
[[gnu::always_inline]] inline V Load(const float* p) {
  V v;
  std::memcpy(&v, p, sizeof v);  // an unaligned vector load
  return v;
}
template <typename V>
[[gnu::always_inline]] inline void Store(float* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}

// One sample's channels as zero-bordered (h + 2) x (w + 2) planes, each `plane()` floats apart.
// In a plane's flat index, output (y, x) is at first() + y * pitch() + x and tap t = 3 ky + kx
// reads offset(t) from it, so a convolution is, per tap, a product of the input shifted by a
// constant: vectors of L consecutive positions from first() on are computed, border columns
// included (computed and discarded). vectors(L) of them cover every output position.
struct Geometry {
  int64_t n, cin, cout, h, w;
  int64_t pitch() const { return w + 2; }
  int64_t first() const { return pitch() + 1; }
  int64_t span() const { return (h - 1) * pitch() + w; }
  int64_t vectors(int lanes) const { return (span() + lanes - 1) / lanes; }
  // The padded map, what the last vector's farthest tap reads, and the last row's spill from
  // a whole-vector row copy (CopyRow), rounded to whole vectors.
  int64_t plane(int lanes) const {
    const int64_t needed =
        std::max({(h + 2) * pitch(), first() + vectors(lanes) * lanes + pitch() + 1,
                  first() + (h - 1) * pitch() + w + 2 * lanes});
    return (needed + lanes - 1) / lanes * lanes;
  }
  int64_t offset(int tap) const { return (tap / 3 - 1) * pitch() + tap % 3 - 1; }
  int64_t taps[9];  // offset(t), computed once rather than in the inner loops
};

struct FreeDeleter {
  void operator()(float* p) const { std::free(p); }
};
using Buffer = std::unique_ptr<float[], FreeDeleter>;

// A zeroed float buffer aligned for the widest vector.
Buffer ZeroedBuffer(int64_t floats) {
  const size_t bytes =
      std::max<size_t>((static_cast<size_t>(floats) * sizeof(float) + 63) / 64 * 64, 64);
  auto* p = static_cast<float*>(std::aligned_alloc(64, bytes));
  RILO_CHECK(p != nullptr) << "out of memory for a " << bytes << "-byte convolution buffer";
  std::memset(p, 0, bytes);
  return Buffer(p);
}

// Copies a row of w floats in whole vectors, reading and writing up to L - 1 floats past its
// end (the callers' layouts absorb the writes), or one by one where the tensor on that side,
// which ends at `end`, would be overrun.
template <typename V>
[[gnu::always_inline]] inline void CopyRow(float* to, const float* from, int64_t w,
                                           const float* tensor_side, const float* end) {
  constexpr int L = kLanes<V>;
  if (tensor_side + (w + L - 1) / L * L > end) {
    for (int64_t x = 0; x < w; ++x) to[x] = from[x];
    return;
  }
  for (int64_t x = 0; x < w; x += L) Store(to + x, Load<V>(from + x));
}

// Sample planes [c][h][w] into the padded planes' interiors. A row's vector copy spills over
// the border cells to its right, the next rows (rewritten by their own copies, which come
// later) and, after the last row, the bottom border; those cells are zeroed again after the
// copies. src_end: where the source tensor ends.
template <typename V>
[[gnu::always_inline]] inline void PackSample(const Geometry& g, int64_t c, int64_t plane,
                                              const float* src, const float* src_end,
                                              float* planes) {
  constexpr int L = kLanes<V>;
  for (int64_t ch = 0; ch < c; ++ch) {
    float* to = planes + ch * plane + g.first();
    const float* from = src + ch * g.h * g.w;
    for (int64_t y = 0; y < g.h; ++y) {
      CopyRow<V>(to + y * g.pitch(), from + y * g.w, g.w, from + y * g.w, src_end);
    }
    for (int64_t y = 0; y < g.h; ++y) {
      to[y * g.pitch() + g.w] = 0;      // the right border
      to[y * g.pitch() + g.w + 1] = 0;  // the next row's left border
    }
    float* after = to + (g.h - 1) * g.pitch() + g.w;
    for (int64_t i = 0; i < L; ++i) after[i] = 0;
  }
}

// Back from the planes: a row's spill lands on the next rows of dst, which are written after
// it. dst_end: where the destination tensor ends.
template <typename V>
[[gnu::always_inline]] inline void UnpackSample(const Geometry& g, int64_t c, int64_t plane,
                                                const float* planes, float* dst,
                                                const float* dst_end) {
  for (int64_t ch = 0; ch < c; ++ch) {
    for (int64_t y = 0; y < g.h; ++y) {
      float* to = dst + (ch * g.h + y) * g.w;
      CopyRow<V>(to, planes + ch * plane + g.first() + y * g.pitch(), g.w, to, dst_end);
    }
  }
}

// out planes [co0, co0 + CO) at vectors [v0, v0 + P): bias[co] + sum over input channels ci
// and taps t of w[ci][t][co] * in[ci] shifted by offset(t). CO x P accumulators in registers;
// each input vector is loaded once and each weight broadcast once per block.
template <typename V, int CO, int P>
[[gnu::always_inline]] inline void ConvolveBlock(const Geometry& g, int64_t plane, int64_t cin,
                                                 int64_t cout, const float* __restrict in,
                                                 const float* __restrict w,
                                                 const float* __restrict bias, int64_t co0,
                                                 int64_t v0, float* __restrict out) {
  constexpr int L = kLanes<V>;
  const int64_t base = g.first() + v0 * L;
  V acc[CO][P];
#pragma GCC unroll 16
  for (int c = 0; c < CO; ++c) {
#pragma GCC unroll 4
    for (int p = 0; p < P; ++p) acc[c][p] = V{} + bias[co0 + c];
  }
  for (int64_t ci = 0; ci < cin; ++ci) {
    const float* in_plane = in + ci * plane + base;
    for (int t = 0; t < 9; ++t) {
      const float* src = in_plane + g.taps[t];
      V x[P];
#pragma GCC unroll 4
      for (int p = 0; p < P; ++p) x[p] = Load<V>(src + p * L);
      const float* wt = w + (ci * 9 + t) * cout + co0;
#pragma GCC unroll 16
      for (int c = 0; c < CO; ++c) {
#pragma GCC unroll 4
        for (int p = 0; p < P; ++p) acc[c][p] += wt[c] * x[p];
      }
    }
  }
#pragma GCC unroll 16
  for (int c = 0; c < CO; ++c) {
#pragma GCC unroll 4
    for (int p = 0; p < P; ++p) Store(out + (co0 + c) * plane + base + p * L, acc[c][p]);
  }
}

// Every output plane of one sample: CO output channels by P vectors at a time, then blocks
// of 4 and single channels for the rest.
template <typename V, int CO, int P>
[[gnu::always_inline]] inline void ConvolveSample(const Geometry& g, int64_t cin, int64_t cout,
                                                  const float* in, const float* w,
                                                  const float* bias, float* out) {
  constexpr int L = kLanes<V>;
  const int64_t plane = g.plane(L);
  const int64_t vectors = g.vectors(L);
  auto blocks = [&]<int B>(int64_t co) {
    int64_t v = 0;
    for (; v + P <= vectors; v += P)
      ConvolveBlock<V, B, P>(g, plane, cin, cout, in, w, bias, co, v, out);
    for (; v < vectors; ++v) ConvolveBlock<V, B, 1>(g, plane, cin, cout, in, w, bias, co, v, out);
  };
  int64_t co = 0;
  for (; co + CO <= cout; co += CO) blocks.template operator()<CO>(co);
  if constexpr (CO > 4) {
    for (; co + 4 <= cout; co += 4) blocks.template operator()<4>(co);
  }
  for (; co < cout; ++co) blocks.template operator()<1>(co);
}

// dw[ci][t][co] += gout[co] . (in[ci] shifted by offset(t)), lane-wise into vectors that are
// summed at the end; gout is zero off the map, so whole vectors may be multiplied. gout comes
// vector-major, gout[v][co] (one pointer and constant offsets for a block of CO output
// channels), one sample after another (`samples` of them; sample s's planes start at
// in + s * cin * plane and its gout vectors at gout + s * vectors * cout). A block holds the
// three taps of one kernel row for CO output channels in registers: each gout vector loaded
// serves three multiply-adds, the row's three input vectors are one float apart, and the
// accumulators (cin * 9 * cout vectors in all, more than the first-level cache holds) are
// read and written once for all the samples.
template <typename V, int CO>
[[gnu::always_inline]] inline void AccumulateWeightGrad(const Geometry& g, int64_t samples,
                                                        const float* __restrict in,
                                                        const V* __restrict gout, V* __restrict dw,
                                                        V* __restrict db) {
  constexpr int L = kLanes<V>;
  const int64_t plane = g.plane(L);
  const int64_t vectors = g.vectors(L);
  const int64_t base = g.first();
  auto accumulate = [&]<int B>(int64_t ci, int ky, int64_t co0) {
    V* row = dw + (ci * 9 + 3 * ky) * g.cout + co0;  // tap kx at row + kx * cout
    V acc[3][B];
#pragma GCC unroll 3
    for (int kx = 0; kx < 3; ++kx) {
#pragma GCC unroll 16
      for (int c = 0; c < B; ++c) acc[kx][c] = row[kx * g.cout + c];
    }
    for (int64_t s = 0; s < samples; ++s) {
      const float* src = in + (s * g.cin + ci) * plane + base + g.taps[3 * ky];
      const V* gv = gout + s * vectors * g.cout + co0;
      for (int64_t v = 0; v < vectors; ++v) {
        const V x0 = Load<V>(src + v * L);
        const V x1 = Load<V>(src + v * L + 1);
        const V x2 = Load<V>(src + v * L + 2);
#pragma GCC unroll 16
        for (int c = 0; c < B; ++c) {
          V d = gv[v * g.cout + c];
          // In a register, not three memory operands: the loads would bound the loop.
          asm("" : "+v"(d));
          acc[0][c] += d * x0;
          acc[1][c] += d * x1;
          acc[2][c] += d * x2;
        }
      }
    }
#pragma GCC unroll 3
    for (int kx = 0; kx < 3; ++kx) {
#pragma GCC unroll 16
      for (int c = 0; c < B; ++c) row[kx * g.cout + c] = acc[kx][c];
    }
  };
  for (int64_t ci = 0; ci < g.cin; ++ci) {
    for (int ky = 0; ky < 3; ++ky) {
      int64_t co = 0;
      for (; co + CO <= g.cout; co += CO) accumulate.template operator()<CO>(ci, ky, co);
      if constexpr (CO > 2) {
        for (; co + 2 <= g.cout; co += 2) accumulate.template operator()<2>(ci, ky, co);
      }
      for (; co < g.cout; ++co) accumulate.template operator()<1>(ci, ky, co);
    }
  }
  for (int64_t co = 0; co < g.cout; ++co) {
    V sum = db[co];
    for (int64_t v = 0; v < samples * vectors; ++v) sum += gout[v * g.cout + co];
    db[co] = sum;
  }
}

// The output gradient's planes, vector-major: to[v][co] = the v-th vector of plane co.
template <typename V>
[[gnu::always_inline]] inline void VectorMajor(const Geometry& g, const float* planes, V* to) {
  constexpr int L = kLanes<V>;
  const int64_t plane = g.plane(L);
  const int64_t vectors = g.vectors(L);
  for (int64_t co = 0; co < g.cout; ++co) {
    for (int64_t v = 0; v < vectors; ++v) {
      to[v * g.cout + co] = Load<V>(planes + co * plane + g.first() + v * L);
    }
  }
}

// One call's operands. Forward reads x, weight, bias and writes y. Backward reads x, weight
// and grad_y and writes grad_weight, grad_bias and, when not null, grad_x.
struct Job {
  Geometry g;
  const float* x;
  const float* weight;  // [cout][cin][3][3]
  const float* bias;
  float* y;
  const float* grad_y;
  float* grad_x;
  float* grad_weight;
  float* grad_bias;
};

template <typename V, int CO, int P>
[[gnu::always_inline]] inline void Forward(const Job& job) {
  const Geometry& g = job.g;
  const int64_t plane = g.plane(kLanes<V>);
  // w[ci][t][co] = weight[co][ci][t]: a block's weights for one input value are adjacent.
  Buffer w = ZeroedBuffer(g.cin * 9 * g.cout);
  for (int64_t co = 0; co < g.cout; ++co) {
    for (int64_t ci = 0; ci < g.cin; ++ci) {
      for (int t = 0; t < 9; ++t)
        w[(ci * 9 + t) * g.cout + co] = job.weight[(co * g.cin + ci) * 9 + t];
    }
  }
  Buffer in = ZeroedBuffer(g.cin * plane);
  Buffer out = ZeroedBuffer(g.cout * plane);
  const float* x_end = job.x + g.n * g.cin * g.h * g.w;
  const float* y_end = job.y + g.n * g.cout * g.h * g.w;
  for (int64_t n = 0; n < g.n; ++n) {
    PackSample<V>(g, g.cin, plane, job.x + n * g.cin * g.h * g.w, x_end, in.get());
    ConvolveSample<V, CO, P>(g, g.cin, g.cout, in.get(), w.get(), job.bias, out.get());
    UnpackSample<V>(g, g.cout, plane, out.get(), job.y + n * g.cout * g.h * g.w, y_end);
  }
}

// Samples per pass of the weight gradient.
constexpr int64_t kWeightGradSamples = 4;

template <typename V, int CO, int P, int CB>
[[gnu::always_inline]] inline void Backward(const Job& job) {
  const Geometry& g = job.g;
  constexpr int L = kLanes<V>;
  constexpr int64_t S = kWeightGradSamples;
  const int64_t plane = g.plane(L);
  const int64_t vectors = g.vectors(L);
  Buffer in = ZeroedBuffer(S * g.cin * plane);
  Buffer gout = ZeroedBuffer(S * g.cout * plane);
  const float* x_end = job.x + g.n * g.cin * g.h * g.w;
  const float* grad_y_end = job.grad_y + g.n * g.cout * g.h * g.w;
  const float* grad_x_end = job.grad_x + g.n * g.cin * g.h * g.w;  // unused when null
  Buffer dw_lanes = ZeroedBuffer(g.cout * g.cin * 9 * L);
  Buffer db_lanes = ZeroedBuffer(g.cout * L);
  Buffer gout_vectors = ZeroedBuffer(S * vectors * g.cout * L);
  V* gv = reinterpret_cast<V*>(gout_vectors.get());
  V* dw = reinterpret_cast<V*>(dw_lanes.get());
  V* db = reinterpret_cast<V*>(db_lanes.get());
  // The input gradient is the convolution of grad_y with the weights transposed and the taps
  // mirrored: wb[co][t][ci] = weight[co][ci][8 - t], no bias.
  const bool input_grad = job.grad_x != nullptr;
  Buffer wb = ZeroedBuffer(input_grad ? g.cout * 9 * g.cin : 1);
  Buffer zero_bias = ZeroedBuffer(g.cin);
  Buffer gin = ZeroedBuffer(input_grad ? g.cin * plane : 1);
  if (input_grad) {
    for (int64_t co = 0; co < g.cout; ++co) {
      for (int64_t ci = 0; ci < g.cin; ++ci) {
        for (int t = 0; t < 9; ++t)
          wb[(co * 9 + t) * g.cin + ci] = job.weight[(co * g.cin + ci) * 9 + 8 - t];
      }
    }
  }
  for (int64_t n0 = 0; n0 < g.n; n0 += S) {
    const int64_t samples = std::min(S, g.n - n0);
    for (int64_t s = 0; s < samples; ++s) {
      const int64_t n = n0 + s;
      float* in_s = in.get() + s * g.cin * plane;
      float* gout_s = gout.get() + s * g.cout * plane;
      PackSample<V>(g, g.cin, plane, job.x + n * g.cin * g.h * g.w, x_end, in_s);
      PackSample<V>(g, g.cout, plane, job.grad_y + n * g.cout * g.h * g.w, grad_y_end, gout_s);
      VectorMajor<V>(g, gout_s, gv + s * vectors * g.cout);
      if (input_grad) {
        ConvolveSample<V, CO, P>(g, g.cout, g.cin, gout_s, wb.get(), zero_bias.get(), gin.get());
        UnpackSample<V>(g, g.cin, plane, gin.get(), job.grad_x + n * g.cin * g.h * g.w, grad_x_end);
      }
    }
    AccumulateWeightGrad<V, CB>(g, samples, in.get(), gv, dw, db);
  }
  auto lane_sum = [](const V& v) {
    float s = 0;
    for (int i = 0; i < L; ++i) s += v[i];
    return s;
  };
  for (int64_t co = 0; co < g.cout; ++co) {
    for (int64_t ci = 0; ci < g.cin; ++ci) {
      for (int t = 0; t < 9; ++t) {
        job.grad_weight[(co * g.cin + ci) * 9 + t] = lane_sum(dw[(ci * 9 + t) * g.cout + co]);
      }
    }
  }
  for (int64_t co = 0; co < g.cout; ++co) job.grad_bias[co] = lane_sum(db[co]);
}

// Register blocking per instruction set: CO output channels by P vectors of accumulators
// (forward and input gradient) and CB output channels (weight gradient), sized to the
// target's vector registers (32 under AVX-512, 16 under AVX2 and SSE2) with room for the
// operands.
template <typename V, int CO, int P, int CB>
[[gnu::always_inline]] inline void Run(const Job& job, bool backward) {
  backward ? Backward<V, CO, P, CB>(job) : Forward<V, CO, P>(job);
}

[[gnu::target("avx512f,avx512vl,fma")]] void RunAvx512(const Job& job, bool backward) {
  Run<Vec16, 8, 3, 8>(job, backward);
}
[[gnu::target("avx2,fma")]] void RunAvx2(const Job& job, bool backward) {
  Run<Vec8, 4, 3, 4>(job, backward);
}
void RunBaseline(const Job& job, bool backward) { Run<Vec4, 4, 3, 4>(job, backward); }

// The build targets the x86-64 baseline (the binaries run on AMD and Intel machines alike), so
// the kernel's instruction set is picked at run time.
using RunFunction = void (*)(const Job&, bool);
bool HasAvx512() {
  __builtin_cpu_init();  // the choice below is made during static initialization
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
}
bool HasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
// Asked of the CPU once, not per convolution.
RunFunction Widest() {
  static const RunFunction widest = HasAvx512() ? RunAvx512 : HasAvx2() ? RunAvx2 : RunBaseline;
  return widest;
}

// The widest output for which Conv3x3Kernel::kDefault uses the kernel. Measured on this
// project's 2-core Intel Xeon (AVX-512), a training step of the policy network
// (`BM_PolicyTrainStep/states:640/channels:C/bf16:0/conv:K`, medians of 3): 8 channels 50.4 ms
// with the kernel against 69.2 ms with oneDNN, 16 channels 138 against 130, 32 channels 395
// against 369; one convolution alone (`BM_Conv3x3`) at 12 channels, forward and backward, 11.0
// against 14.7 ms. oneDNN's blocked layouts are built for 16-channel blocks.
constexpr int64_t kDefaultMaxChannels = 12;

// RILO_CONV3X3 in the environment picks the process's choice: "default", "libtorch" or
// "kernel" (for A/B runs of whole jobs: every role process inherits it).
Conv3x3Kernel FromEnvironment() {
  const char* value = std::getenv("RILO_CONV3X3");
  if (value == nullptr || std::strcmp(value, "default") == 0 || *value == '\0') {
    return Conv3x3Kernel::kDefault;
  }
  if (std::strcmp(value, "libtorch") == 0) return Conv3x3Kernel::kLibTorch;
  if (std::strcmp(value, "kernel") == 0) return Conv3x3Kernel::kKernel;
  std::fprintf(stderr, "rilo: RILO_CONV3X3=%s is not one of default, libtorch, kernel\n", value);
  std::exit(2);
}

std::atomic<Conv3x3Kernel> chosen{FromEnvironment()};

// nullptr: torch::conv2d.
RunFunction RunFor(Conv3x3Kernel kernel, int64_t cout) {
  switch (kernel) {
    case Conv3x3Kernel::kDefault:
      return cout <= kDefaultMaxChannels ? Widest() : nullptr;
    case Conv3x3Kernel::kLibTorch:
      return nullptr;
    case Conv3x3Kernel::kKernel:
      return Widest();
    case Conv3x3Kernel::kAvx2:
      return RunAvx2;
    case Conv3x3Kernel::kBaseline:
      return RunBaseline;
  }
  return nullptr;
}

void RunKernel(RunFunction run, const Job& job, bool backward) {
  if (job.g.n > 0) run(job, backward);
}

Geometry GeometryOf(const torch::Tensor& x, const torch::Tensor& weight) {
  Geometry g{x.size(0), x.size(1), weight.size(0), x.size(2), x.size(3), {}};
  for (int t = 0; t < 9; ++t) g.taps[t] = g.offset(t);
  return g;
}

class Conv3x3Function : public torch::autograd::Function<Conv3x3Function> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x_in,
                               const torch::Tensor& weight_in, const torch::Tensor& bias_in,
                               RunFunction run) {
    const torch::Tensor x = x_in.contiguous();
    const torch::Tensor weight = weight_in.contiguous();
    const torch::Tensor bias = bias_in.contiguous();
    const Geometry g = GeometryOf(x, weight);
    torch::Tensor y = torch::empty({g.n, g.cout, g.h, g.w}, x.options());
    Job job{};
    job.g = g;
    job.x = x.data_ptr<float>();
    job.weight = weight.data_ptr<float>();
    job.bias = bias.data_ptr<float>();
    job.y = y.data_ptr<float>();
    RunKernel(run, job, false);
    ctx->save_for_backward({x, weight});
    ctx->saved_data["run"] = reinterpret_cast<int64_t>(run);
    return y;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const variable_list saved = ctx->get_saved_variables();
    const torch::Tensor& x = saved[0];
    const torch::Tensor& weight = saved[1];
    const torch::Tensor grad_y = grads[0].contiguous();
    const Geometry g = GeometryOf(x, weight);
    const auto run = reinterpret_cast<RunFunction>(ctx->saved_data["run"].toInt());
    const bool input_grad = ctx->needs_input_grad(0);
    torch::Tensor grad_x = input_grad ? torch::empty_like(x) : torch::Tensor();
    torch::Tensor grad_weight = torch::empty_like(weight);
    torch::Tensor grad_bias = torch::empty({g.cout}, weight.options());
    Job job{};
    job.g = g;
    job.x = x.data_ptr<float>();
    job.weight = weight.data_ptr<float>();
    job.grad_y = grad_y.data_ptr<float>();
    job.grad_x = input_grad ? grad_x.data_ptr<float>() : nullptr;
    job.grad_weight = grad_weight.data_ptr<float>();
    job.grad_bias = grad_bias.data_ptr<float>();
    RunKernel(run, job, true);
    return {grad_x, grad_weight, grad_bias, torch::Tensor()};
  }
};

// The kernel's version for these operands under the current choice, or nullptr where the
// kernel does not apply: one decision for Conv3x3KernelApplies and Conv3x3 alike.
RunFunction KernelFor(const torch::Tensor& x, const torch::Tensor& weight,
                      const torch::Tensor& bias) {
  if (!x.defined() || !weight.defined() || !bias.defined()) return nullptr;
  for (const torch::Tensor* t : {&x, &weight, &bias}) {
    if (t->scalar_type() != torch::kFloat32 || !t->device().is_cpu()) return nullptr;
  }
  if (x.dim() != 4 || weight.dim() != 4 || bias.dim() != 1) return nullptr;
  const int64_t cout = weight.size(0);
  if (cout < 1 || weight.size(1) != x.size(1) || weight.size(2) != 3 || weight.size(3) != 3) {
    return nullptr;
  }
  if (bias.size(0) != cout || x.size(1) < 1 || x.size(2) < 1 || x.size(3) < 1) return nullptr;
  return RunFor(chosen.load(std::memory_order_relaxed), cout);
}

}  // namespace

bool Conv3x3KernelApplies(const torch::Tensor& x, const torch::Tensor& weight,
                          const torch::Tensor& bias) {
  return KernelFor(x, weight, bias) != nullptr;
}

torch::Tensor Conv3x3(const torch::Tensor& x, const torch::Tensor& weight,
                      const torch::Tensor& bias) {
  const RunFunction run = KernelFor(x, weight, bias);
  if (run == nullptr) return torch::conv2d(x, weight, bias, 1, 1);
  return Conv3x3Function::apply(x, weight, bias, run);
}

bool SetConv3x3Kernel(Conv3x3Kernel kernel) {
  if (kernel == Conv3x3Kernel::kAvx2 && !HasAvx2()) return false;
  chosen.store(kernel, std::memory_order_relaxed);
  return true;
}

}  // namespace rilo::model
