#include "common/record_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "common/crc32c.h"
#include "common/file_util.h"
#include "common/rng.h"
#include "tests/testing/temp_path.h"

namespace rilo {
namespace {

struct FramedLog {
  std::vector<std::string> payloads;
  std::vector<size_t> ends;  // byte offset just past each record
  std::string bytes;
};

FramedLog MakeLog(const std::vector<std::string>& payloads) {
  FramedLog log;
  log.payloads = payloads;
  for (const std::string& p : payloads) {
    AppendFramedRecord(p, &log.bytes);
    log.ends.push_back(log.bytes.size());
  }
  return log;
}

std::vector<std::string> RandomPayloads(int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    std::string p(rng.Uniform(40), '\0');
    for (char& c : p) c = static_cast<char>(rng.Next());
    out.push_back(p);
  }
  return out;
}

struct ReadResult {
  std::vector<std::string> payloads;
  ReadReport report;
  bool threw = false;
  std::string error;
};

ReadResult ReadAll(std::string_view bytes, ReadMode mode, uint64_t cap = kDefaultMaxRecordBytes,
                   size_t buffer = 64) {
  RecordReaderOptions options;
  options.mode = mode;
  options.max_record_bytes = cap;
  options.buffer_bytes = buffer;
  RecordReader reader(MakeMemorySource(bytes), options);
  ReadResult result;
  std::string_view payload;
  try {
    while (reader.Next(&payload)) result.payloads.emplace_back(payload);
  } catch (const RecordFormatError& e) {
    result.threw = true;
    result.error = e.what();
  }
  result.report = reader.report();
  return result;
}

using ::rilo::testing::TempPath;

off_t FileSize(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0);
  return st.st_size;
}

TEST(RecordFramingTest, MatchesTheTfRecordLayout) {
  std::string bytes;
  AppendFramedRecord("abc", &bytes);
  ASSERT_EQ(bytes.size(), 8u + 4u + 3u + 4u);
  uint64_t length;
  std::memcpy(&length, bytes.data(), 8);
  EXPECT_EQ(length, 3u);
  uint32_t length_crc;
  std::memcpy(&length_crc, bytes.data() + 8, 4);
  EXPECT_EQ(length_crc, crc32c::Mask(crc32c::Value(bytes.data(), 8)));
  EXPECT_EQ(bytes.substr(12, 3), "abc");
  uint32_t data_crc;
  std::memcpy(&data_crc, bytes.data() + 15, 4);
  EXPECT_EQ(data_crc, crc32c::Mask(crc32c::Value(std::string_view("abc"))));
}

TEST(RecordReaderTest, RoundTripsPayloadsOfEverySizeIncludingEmptyAndLargerThanTheBuffer) {
  std::vector<std::string> payloads = RandomPayloads(50, 1);
  payloads.push_back("");
  payloads.push_back(std::string(100000, 'x'));
  const FramedLog log = MakeLog(payloads);
  const ReadResult r = ReadAll(log.bytes, ReadMode::kStrict, kDefaultMaxRecordBytes, 16);
  EXPECT_FALSE(r.threw) << r.error;
  EXPECT_EQ(r.payloads, payloads);
  EXPECT_TRUE(r.report.clean());
  EXPECT_EQ(r.report.records, payloads.size());
  EXPECT_EQ(r.report.record_bytes, log.bytes.size());
}

TEST(RecordReaderTest, TruncationAtEveryOffsetReturnsExactlyTheCompleteRecordsBeforeTheCut) {
  const FramedLog log = MakeLog(RandomPayloads(6, 2));
  for (size_t cut = 0; cut <= log.bytes.size(); ++cut) {
    size_t complete = 0;
    while (complete < log.ends.size() && log.ends[complete] <= cut) ++complete;
    const size_t kept_bytes = complete == 0 ? 0 : log.ends[complete - 1];
    const std::vector<std::string> expected(log.payloads.begin(),
                                            log.payloads.begin() + static_cast<long>(complete));
    const std::string_view bytes(log.bytes.data(), cut);

    const ReadResult tolerant = ReadAll(bytes, ReadMode::kTolerant);
    EXPECT_FALSE(tolerant.threw);
    EXPECT_EQ(tolerant.payloads, expected) << "cut at " << cut;
    EXPECT_EQ(tolerant.report.torn_tail_bytes, cut - kept_bytes) << "cut at " << cut;
    EXPECT_EQ(tolerant.report.corrupt_bytes, 0u);
    EXPECT_EQ(tolerant.report.problem_count, cut == kept_bytes ? 0u : 1u);
    if (cut != kept_bytes) {
      ASSERT_EQ(tolerant.report.problems.size(), 1u);
      EXPECT_EQ(tolerant.report.problems[0].kind, ReadProblem::Kind::kTornTail);
      EXPECT_EQ(tolerant.report.problems[0].offset, kept_bytes);
    }

    const ReadResult strict = ReadAll(bytes, ReadMode::kStrict);
    EXPECT_EQ(strict.payloads, expected) << "cut at " << cut;
    EXPECT_EQ(strict.threw, cut != kept_bytes) << "cut at " << cut;
  }
}

TEST(RecordReaderTest, EverySingleBitFlipIsDetectedAndOnlyTheDamagedRecordIsLost) {
  const FramedLog log = MakeLog(RandomPayloads(4, 3));
  for (size_t byte = 0; byte < log.bytes.size(); ++byte) {
    size_t damaged = 0;
    while (log.ends[damaged] <= byte) ++damaged;
    std::vector<std::string> expected = log.payloads;
    expected.erase(expected.begin() + static_cast<long>(damaged));
    for (int bit = 0; bit < 8; ++bit) {
      std::string bytes = log.bytes;
      bytes[byte] = static_cast<char>(bytes[byte] ^ (1 << bit));

      const ReadResult strict = ReadAll(bytes, ReadMode::kStrict);
      EXPECT_TRUE(strict.threw) << "byte " << byte << " bit " << bit;
      // What a strict reader returned before it stopped is undamaged data.
      for (size_t i = 0; i < strict.payloads.size(); ++i) {
        EXPECT_EQ(strict.payloads[i], log.payloads[i]);
      }

      const ReadResult tolerant = ReadAll(bytes, ReadMode::kTolerant);
      EXPECT_EQ(tolerant.payloads, expected) << "byte " << byte << " bit " << bit;
      EXPECT_GE(tolerant.report.problem_count, 1u);
      ASSERT_FALSE(tolerant.report.problems.empty());
      const size_t start = damaged == 0 ? 0 : log.ends[damaged - 1];
      EXPECT_EQ(tolerant.report.problems[0].offset, start) << "byte " << byte << " bit " << bit;
    }
  }
}

std::string OversizedHeader(uint64_t length) {
  std::string bytes(reinterpret_cast<const char*>(&length), 8);
  const uint32_t crc = crc32c::Mask(crc32c::Value(bytes.data(), 8));
  bytes.append(reinterpret_cast<const char*>(&crc), 4);
  return bytes;
}

TEST(RecordReaderTest, LengthAboveTheCapIsRejectedAndReadingResumesAfterIt) {
  std::string bytes;
  AppendFramedRecord("before", &bytes);
  const size_t bad_at = bytes.size();
  bytes += OversizedHeader(uint64_t{1} << 40);
  bytes += "junk";
  AppendFramedRecord("after", &bytes);

  const ReadResult strict = ReadAll(bytes, ReadMode::kStrict, 1 << 20);
  EXPECT_TRUE(strict.threw);
  EXPECT_NE(strict.error.find("above the size cap"), std::string::npos) << strict.error;
  EXPECT_NE(strict.error.find(std::to_string(uint64_t{1} << 40)), std::string::npos);
  EXPECT_EQ(strict.payloads, std::vector<std::string>{"before"});

  const ReadResult tolerant = ReadAll(bytes, ReadMode::kTolerant, 1 << 20);
  EXPECT_EQ(tolerant.payloads, (std::vector<std::string>{"before", "after"}));
  ASSERT_EQ(tolerant.report.problems.size(), 1u);
  EXPECT_EQ(tolerant.report.problems[0].kind, ReadProblem::Kind::kOversizedLength);
  EXPECT_EQ(tolerant.report.problems[0].offset, bad_at);
  EXPECT_EQ(tolerant.report.corrupt_bytes, 12u + 4u);
}

TEST(RecordReaderTest, GarbageAfterTheLastRecordIsCorruptionNotData) {
  std::string bytes;
  AppendFramedRecord("only", &bytes);
  bytes += std::string(40, '\x5a');
  const ReadResult tolerant = ReadAll(bytes, ReadMode::kTolerant);
  EXPECT_EQ(tolerant.payloads, std::vector<std::string>{"only"});
  EXPECT_EQ(tolerant.report.corrupt_bytes + tolerant.report.torn_tail_bytes, 40u);
}

TEST(RecordWriterTest, WritesReadableFilesAndRefusesToClobber) {
  const std::string path = TempPath("clobber");
  std::filesystem::remove(path);
  {
    RecordWriter writer(path);
    writer.Write("one");
    writer.Write("two");
    writer.Close();
    EXPECT_EQ(writer.records_written(), 2u);
  }
  EXPECT_THROW(RecordWriter{path}, InputError);
  RecordReader reader = RecordReader::OpenFile(path);
  std::string_view p;
  ASSERT_TRUE(reader.Next(&p));
  EXPECT_EQ(p, "one");
  ASSERT_TRUE(reader.Next(&p));
  EXPECT_EQ(p, "two");
  EXPECT_FALSE(reader.Next(&p));

  RecordWriterOptions overwrite;
  overwrite.overwrite = true;
  { RecordWriter writer(path, overwrite); }
  EXPECT_EQ(FileSize(path), 0);
  std::filesystem::remove(path);
}

TEST(RecordWriterTest, DataReachesTheFileWithinTheSyncInterval) {
  const std::string path = TempPath("interval");
  std::filesystem::remove(path);
  RecordWriterOptions lazy;
  lazy.sync_interval = std::chrono::hours(1);
  lazy.buffer_bytes = 1 << 20;
  {
    RecordWriter writer(path, lazy);
    writer.Write("buffered");
    EXPECT_EQ(FileSize(path), 0);  // still buffered: the interval is not up
    writer.Sync();
    EXPECT_EQ(FileSize(path), static_cast<off_t>(writer.bytes_written()));
  }
  std::filesystem::remove(path);

  RecordWriterOptions eager;
  eager.sync_interval = std::chrono::milliseconds(0);
  RecordWriter writer(path, eager);
  for (int i = 0; i < 3; ++i) {
    writer.Write("record");
    EXPECT_EQ(FileSize(path), static_cast<off_t>(writer.bytes_written()));
  }
  writer.Close();
  std::filesystem::remove(path);
}

TEST(RecordReaderTest, MissingFileNamesThePath) {
  try {
    RecordReader::OpenFile("/nonexistent/rilo.tfrecord");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rilo.tfrecord"), std::string::npos);
  }
}

}  // namespace
}  // namespace rilo

namespace rilo {
namespace {

// A length field that passes its checksum but points far past the end is damage when whole
// records follow it: the reader resynchronizes and returns them (it used to drop the rest of
// the file as a torn tail).
TEST(RecordReaderResyncTest, ALengthPastTheEndDoesNotHideTheRecordsAfterIt) {
  const std::vector<std::string> payloads = {"first", "second", "third"};
  std::string bytes;
  AppendFramedRecord(payloads[0], &bytes);
  const uint64_t bogus = 1 << 20;
  char length[8];
  std::memcpy(length, &bogus, 8);
  bytes.append(length, 8);
  const uint32_t crc = crc32c::Mask(crc32c::Value(length, 8));
  bytes.append(reinterpret_cast<const char*>(&crc), 4);
  const size_t damage_at = bytes.size() - kRecordHeaderBytes;
  AppendFramedRecord(payloads[1], &bytes);
  AppendFramedRecord(payloads[2], &bytes);
  RecordReaderOptions options;
  options.mode = ReadMode::kTolerant;
  RecordReader reader(MakeMemorySource(bytes), options);
  std::vector<std::string> got;
  std::string_view p;
  while (reader.Next(&p)) got.emplace_back(p);
  EXPECT_EQ(got, payloads);
  ASSERT_EQ(reader.report().problems.size(), 1u);
  EXPECT_EQ(reader.report().problems[0].kind, ReadProblem::Kind::kLengthPastEnd);
  EXPECT_EQ(reader.report().problems[0].offset, damage_at);
  EXPECT_EQ(reader.report().problems[0].bytes, kRecordHeaderBytes);
  EXPECT_EQ(reader.report().torn_tail_bytes, 0u);
  EXPECT_NE(reader.report().Summary().find("1 damaged stretches (at least 1 record lost)"),
            std::string::npos)
      << reader.report().Summary();
  // With nothing whole after it, the same length is a torn tail, as before.
  RecordReader torn(MakeMemorySource(std::string_view(bytes).substr(0, damage_at + 20)), options);
  got.clear();
  while (torn.Next(&p)) got.emplace_back(p);
  EXPECT_EQ(got, std::vector<std::string>{"first"});
  EXPECT_EQ(torn.report().torn_tail_bytes, 20u);
}

}  // namespace
}  // namespace rilo
