// CRC32C (Castagnoli), the checksum of TFRecord framing, and TFRecord's masking of it.
// Uses the SSE4.2 crc32 instruction when the CPU has it, a table otherwise; both give the
// same values. Thread-safe: pure functions.
#ifndef RILO_COMMON_CRC32C_H_
#define RILO_COMMON_CRC32C_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace rilo::crc32c {

// CRC32C of data, continuing from the CRC `crc` of the bytes before it (0 to start).
uint32_t Extend(uint32_t crc, const void* data, size_t size);

inline uint32_t Value(const void* data, size_t size) { return Extend(0, data, size); }
inline uint32_t Value(std::string_view data) { return Extend(0, data.data(), data.size()); }

// TFRecord stores masked CRCs so that a CRC of data that itself holds CRCs stays strong.
constexpr uint32_t kMaskDelta = 0xa282ead8u;
constexpr uint32_t Mask(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + kMaskDelta; }
constexpr uint32_t Unmask(uint32_t masked) {
  const uint32_t rot = masked - kMaskDelta;
  return (rot >> 17) | (rot << 15);
}

// True when the hardware path is in use (for benchmarks and logs).
bool UsesHardware();

namespace internal {
// The table path alone, so tests can compare it with the hardware path.
uint32_t ExtendPortableForTest(uint32_t crc, const void* data, size_t size);
}  // namespace internal

}  // namespace rilo::crc32c

#endif  // RILO_COMMON_CRC32C_H_
