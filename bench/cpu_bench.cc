// The core's own fp32 arithmetic ceiling, to read the networks' GFLOP/s against: a loop of
// independent fused multiply-adds on registers (no memory traffic), AVX-512 where the CPU has
// it, else AVX2. `threads:2` runs the same loop on two threads at once; if the two vCPUs were
// hyperthreads of one core, each would get about half.
//
// GFLOP/s counts 2 FLOPs per multiply-add, as model_bench.cc does.
#include <benchmark/benchmark.h>

#include <immintrin.h>

#include <thread>

namespace rilo::bench {
namespace {

constexpr int kChains =
    24;  // more independent chains than FMA latency x ports, so not latency bound
constexpr long kRounds = 20'000'000;

__attribute__((target("avx512f"))) double Avx512Flops(float seed) {
  __m512 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm512_set1_ps(seed + static_cast<float>(i));
  const __m512 m = _mm512_set1_ps(0.9999999f);
  const __m512 c = _mm512_set1_ps(1e-7f);
  for (long r = 0; r < kRounds; ++r) {
#pragma GCC unroll 32
    for (int i = 0; i < kChains; ++i) acc[i] = _mm512_fmadd_ps(acc[i], m, c);
  }
  alignas(64) float lanes[16];
  float sum = 0;
  for (int i = 0; i < kChains; ++i) {
    _mm512_store_ps(lanes, acc[i]);
    for (float v : lanes) sum += v;
  }
  benchmark::DoNotOptimize(sum);
  return 2.0 * 16 * kChains * static_cast<double>(kRounds);
}

__attribute__((target("avx2,fma"))) double Avx2Flops(float seed) {
  __m256 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm256_set1_ps(seed + static_cast<float>(i));
  const __m256 m = _mm256_set1_ps(0.9999999f);
  const __m256 c = _mm256_set1_ps(1e-7f);
  for (long r = 0; r < kRounds; ++r) {
#pragma GCC unroll 32
    for (int i = 0; i < kChains; ++i) acc[i] = _mm256_fmadd_ps(acc[i], m, c);
  }
  alignas(32) float lanes[8];
  float sum = 0;
  for (int i = 0; i < kChains; ++i) {
    _mm256_store_ps(lanes, acc[i]);
    for (float v : lanes) sum += v;
  }
  benchmark::DoNotOptimize(sum);
  return 2.0 * 8 * kChains * static_cast<double>(kRounds);
}

double Flops(bool avx512, float seed) { return avx512 ? Avx512Flops(seed) : Avx2Flops(seed); }

// {threads}: GFLOP/s is per thread, so 2 threads on two real cores read the same as 1.
void FmaPeak(benchmark::State& state) {
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (!avx512 && !__builtin_cpu_supports("fma")) {
    state.SkipWithError("this CPU has neither AVX-512 nor FMA");
    return;
  }
  const bool two = state.range(0) == 2;
  double flops = 0;
  for (auto _ : state) {
    std::thread other;
    if (two) other = std::thread([avx512] { Flops(avx512, 2.0f); });
    flops += Flops(avx512, 1.0f);
    if (two) other.join();
  }
  state.SetLabel(avx512 ? "avx512" : "avx2");
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsRate);
}

BENCHMARK(FmaPeak)
    ->Name("BM_FmaPeak")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rilo::bench
