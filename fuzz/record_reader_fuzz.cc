// libFuzzer target for the log readers: any input, in strict and tolerant mode, must neither
// crash nor return damaged data, and a tolerant read must account for every input byte as a
// verified record, a torn tail or skipped corruption.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "common/crc32c.h"
#include "common/record_io.h"
#include "trajectory_log/trajectory_log.h"

namespace {

void Fail(const char* what) {
  std::fprintf(stderr, "invariant violated: %s\n", what);
  std::abort();
}

void ReadFraming(std::string_view bytes, rilo::ReadMode mode) {
  rilo::RecordReaderOptions options;
  options.mode = mode;
  options.max_record_bytes = 1 << 16;
  options.buffer_bytes = 64;  // small, so refills and compaction are exercised
  rilo::RecordReader reader(rilo::MakeMemorySource(bytes), options);
  std::string_view payload;
  try {
    while (reader.Next(&payload)) {
      // A returned record is one that was framed in the input with both checksums intact.
      const uint64_t at = reader.record_offset();
      if (at + 16 + payload.size() > bytes.size()) Fail("record beyond the input");
      if (bytes.substr(at + 12, payload.size()) != payload) Fail("payload differs from input");
      uint32_t stored;
      std::memcpy(&stored, bytes.data() + at + 12 + payload.size(), 4);
      if (rilo::crc32c::Unmask(stored) != rilo::crc32c::Value(payload)) Fail("bad CRC returned");
    }
  } catch (const rilo::RecordFormatError&) {
    if (mode == rilo::ReadMode::kTolerant) Fail("tolerant reader threw");
    return;
  }
  const rilo::ReadReport& r = reader.report();
  if (mode == rilo::ReadMode::kTolerant &&
      r.record_bytes + r.torn_tail_bytes + r.corrupt_bytes != bytes.size()) {
    Fail("tolerant read does not account for every byte");
  }
}

void ReadLog(std::string_view bytes, rilo::ReadMode mode) {
  rilo::RecordReaderOptions options;
  options.mode = mode;
  options.max_record_bytes = 1 << 16;
  options.buffer_bytes = 4096;
  try {
    rilo::trajlog::TrajectoryLogReader reader(rilo::MakeMemorySource(bytes), options);
    rilo::Trajectory t;
    while (reader.Next(&t)) {
      reader.Validate(t);  // must not throw now
    }
  } catch (const rilo::InputError&) {
    // Refusing bad input with a typed error is the expected outcome.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  ReadFraming(bytes, rilo::ReadMode::kStrict);
  ReadFraming(bytes, rilo::ReadMode::kTolerant);
  ReadLog(bytes, rilo::ReadMode::kStrict);
  ReadLog(bytes, rilo::ReadMode::kTolerant);
  return 0;
}
