// Record framing for every rilo log: TFRecord's format, so that any TFRecord reader can read
// our files. Each record is
//   uint64 length | uint32 masked_crc32c(length) | payload[length] | uint32 masked_crc32c(payload)
// with all integers little-endian. Writers append whole records and fsync at a bounded
// interval; readers verify both checksums, cap the length before allocating, and either stop
// at the first damage (strict) or skip it and report what they dropped (tolerant).
// Thread safety: a RecordWriter or RecordReader is used by one thread at a time.
#ifndef RILO_COMMON_RECORD_IO_H_
#define RILO_COMMON_RECORD_IO_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "common/file_util.h"

namespace rilo {

inline constexpr size_t kRecordHeaderBytes = 12;  // length + its CRC
inline constexpr size_t kRecordFooterBytes = 4;   // payload CRC
// Largest payload a reader accepts unless told otherwise. Demo trajectories are a few
// hundred bytes; weight snapshots stay well below this.
inline constexpr uint64_t kDefaultMaxRecordBytes = uint64_t{64} << 20;

// Appends one framed record holding `payload` to `out`.
void AppendFramedRecord(std::string_view payload, std::string* out);

// ---------------------------------------------------------------------------------------------
// Writing

struct RecordWriterOptions {
  // Buffered records are written out and fsynced at least this often while records keep
  // arriving, and always on Sync() and Close().
  std::chrono::milliseconds sync_interval{1000};
  // Buffered bytes that trigger a write(2) (without fsync) before the interval is up.
  size_t buffer_bytes = size_t{1} << 20;
  // Replace an existing file. Off by default: an existing log is never clobbered silently.
  bool overwrite = false;
};

class RecordWriter {
 public:
  // Creates `path`; throws IoError (or InputError when it exists and overwrite is off).
  RecordWriter(std::string path, RecordWriterOptions options = {});
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  // Closes if still open; an error then is printed, not thrown.
  ~RecordWriter();

  void Write(std::string_view payload);
  // Writes out the buffer and fsyncs the file.
  void Sync();
  // Sync, close, and fsync the directory so the file's name is durable too.
  void Close();

  uint64_t records_written() const { return records_; }
  uint64_t bytes_written() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  void WriteOut();

  std::string path_;
  RecordWriterOptions options_;
  UniqueFd fd_;
  std::string buffer_;
  std::chrono::steady_clock::time_point last_sync_;
  uint64_t records_ = 0;
  uint64_t bytes_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Reading

// Where a RecordReader gets its bytes.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Reads up to `size` bytes into dst; returns the count, 0 only at the end. Throws IoError.
  virtual size_t Read(char* dst, size_t size) = 0;
  // Names the source in messages (a path, or "<memory>").
  virtual const std::string& name() const = 0;
};

std::unique_ptr<ByteSource> OpenFileSource(const std::string& path);
// Reads from a caller-owned buffer that must outlive the source.
std::unique_ptr<ByteSource> MakeMemorySource(std::string_view data, std::string name = "<memory>");

enum class ReadMode {
  kStrict,    // the first damage throws RecordFormatError
  kTolerant,  // damage is skipped, counted and listed in the report
};

struct RecordReaderOptions {
  ReadMode mode = ReadMode::kStrict;
  // A declared length above this is damage, rejected before anything is allocated for it.
  uint64_t max_record_bytes = kDefaultMaxRecordBytes;
  size_t buffer_bytes = size_t{1} << 20;
};

// One stretch of the input the reader did not return as data.
struct ReadProblem {
  enum class Kind {
    kTornTail,            // the input ends inside a record: a crash mid-append
    kBadLengthChecksum,   // a length field that fails its CRC, and what follows up to the
                          // next valid record
    kOversizedLength,     // a length above max_record_bytes, and what follows likewise
    kBadPayloadChecksum,  // a well-framed record whose payload fails its CRC
    kLengthPastEnd,       // a length that passes its CRC but points past the end of the
                          // input, with whole records after it (resynchronized on)
  };
  Kind kind;
  uint64_t offset;     // byte offset where the stretch starts
  uint64_t bytes;      // its length
  std::string detail;  // e.g. the declared length of an oversized record; may be empty
  std::string Describe() const;
};

struct ReadReport {
  uint64_t records = 0;               // verified records returned
  uint64_t record_bytes = 0;          // framed bytes of those records
  uint64_t torn_tail_bytes = 0;       // bytes of an incomplete last record, dropped
  uint64_t corrupt_bytes = 0;         // bytes dropped as damage other than a torn tail
  uint64_t problem_count = 0;         // all problems, also those beyond the list's cap
  std::vector<ReadProblem> problems;  // the first kMaxListedProblems of them
  static constexpr size_t kMaxListedProblems = 100;

  bool clean() const { return problem_count == 0; }
  // One line: records, and what was dropped, for logs and `rilo log stat`.
  std::string Summary() const;
};

// Damage found by a strict reader; names the source, the offset and what is wrong.
class RecordFormatError : public DataError {
 public:
  RecordFormatError(const std::string& source, const ReadProblem& problem);
  const ReadProblem& problem() const { return problem_; }

 private:
  ReadProblem problem_;
};

class RecordReader {
 public:
  explicit RecordReader(std::unique_ptr<ByteSource> source, RecordReaderOptions options = {});
  // Opens a file; throws IoError.
  static RecordReader OpenFile(const std::string& path, RecordReaderOptions options = {});

  // Sets *payload to the next verified record's payload, valid until the next call, and
  // returns true; returns false at the end of the input. Strict mode throws RecordFormatError
  // at the first damage; tolerant mode skips it and records it in report().
  bool Next(std::string_view* payload);

  // Byte offset of the record Next() returned last.
  uint64_t record_offset() const { return record_offset_; }
  const ReadReport& report() const { return report_; }
  const std::string& source_name() const { return source_->name(); }
  // Changes the mode for the records read from now on (a log reads its header strictly).
  void SetMode(ReadMode mode) { options_.mode = mode; }

 private:
  // Makes at least `size` bytes available from pos_, reading more as needed; false when the
  // input ends first.
  bool Fill(size_t size);
  size_t available() const { return end_ - pos_; }
  uint64_t offset() const { return buffer_offset_ + pos_; }
  void AddProblem(ReadProblem::Kind kind, uint64_t offset, uint64_t bytes, std::string detail = {});
  void EndResync();

  std::unique_ptr<ByteSource> source_;
  RecordReaderOptions options_;
  std::vector<char> buffer_;
  size_t pos_ = 0;
  size_t end_ = 0;
  uint64_t buffer_offset_ = 0;  // input offset of buffer_[0]
  bool eof_ = false;
  bool resyncing_ = false;
  ReadProblem::Kind resync_kind_ = ReadProblem::Kind::kBadLengthChecksum;
  uint64_t resync_start_ = 0;
  uint64_t record_offset_ = 0;
  ReadReport report_;
};

}  // namespace rilo

#endif  // RILO_COMMON_RECORD_IO_H_
