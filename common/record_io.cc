#include "common/record_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/check.h"
#include "common/crc32c.h"

namespace rilo {
namespace {

// The framing is little-endian on disk; these hosts are too, and the static_assert keeps it
// that way rather than silently writing foreign logs.
static_assert(std::endian::native == std::endian::little, "rilo logs assume a little-endian host");

uint64_t LoadU64(const char* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

uint32_t LoadU32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

void AppendU64(uint64_t v, std::string* out) { out->append(reinterpret_cast<const char*>(&v), 8); }
void AppendU32(uint32_t v, std::string* out) { out->append(reinterpret_cast<const char*>(&v), 4); }

class FileSource final : public ByteSource {
 public:
  explicit FileSource(std::string path)
      : path_(std::move(path)), fd_(OpenOrThrow(path_, O_RDONLY)) {}

  size_t Read(char* dst, size_t size) override {
    while (true) {
      const ssize_t n = ::read(fd_.get(), dst, size);
      if (n >= 0) return static_cast<size_t>(n);
      if (errno != EINTR) throw IoError(ErrnoMessage("cannot read", path_, errno));
    }
  }
  const std::string& name() const override { return path_; }

 private:
  std::string path_;
  UniqueFd fd_;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(std::string_view data, std::string name) : data_(data), name_(std::move(name)) {}

  size_t Read(char* dst, size_t size) override {
    const size_t n = std::min(size, data_.size());
    std::memcpy(dst, data_.data(), n);
    data_.remove_prefix(n);
    return n;
  }
  const std::string& name() const override { return name_; }

 private:
  std::string_view data_;
  std::string name_;
};

const char* KindName(ReadProblem::Kind kind) {
  switch (kind) {
    case ReadProblem::Kind::kTornTail:
      return "torn tail (input ends inside a record)";
    case ReadProblem::Kind::kBadLengthChecksum:
      return "length checksum mismatch";
    case ReadProblem::Kind::kOversizedLength:
      return "record length above the size cap";
    case ReadProblem::Kind::kBadPayloadChecksum:
      return "payload checksum mismatch";
    case ReadProblem::Kind::kLengthPastEnd:
      return "record length past the end of the input, whole records after it";
  }
  return "unknown damage";
}

}  // namespace

void AppendFramedRecord(std::string_view payload, std::string* out) {
  const uint64_t length = payload.size();
  char length_bytes[8];
  std::memcpy(length_bytes, &length, 8);
  AppendU64(length, out);
  AppendU32(crc32c::Mask(crc32c::Value(length_bytes, 8)), out);
  out->append(payload);
  AppendU32(crc32c::Mask(crc32c::Value(payload)), out);
}

// ---------------------------------------------------------------------------------------------
// RecordWriter

RecordWriter::RecordWriter(std::string path, RecordWriterOptions options)
    : path_(std::move(path)), options_(options) {
  const int flags = O_WRONLY | O_CREAT | (options_.overwrite ? O_TRUNC : O_EXCL);
  const int fd = ::open(path_.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) {
    struct stat st {};
    if ((errno == EEXIST || errno == EISDIR) && ::stat(path_.c_str(), &st) == 0 &&
        S_ISDIR(st.st_mode)) {
      throw InputError(path_ + " is a folder; a log is written to a file");
    }
    if (errno == EEXIST) {
      throw InputError("refusing to overwrite existing file " + path_ +
                       " (remove it, or replace it with --force)");
    }
    throw IoError(ErrnoMessage("cannot create", path_, errno));
  }
  fd_ = UniqueFd(fd);
  buffer_.reserve(options_.buffer_bytes + 4096);
  last_sync_ = std::chrono::steady_clock::now();
}

RecordWriter::~RecordWriter() {
  if (!fd_.valid()) return;
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rilo: closing %s failed: %s\n", path_.c_str(), e.what());
  }
}

void RecordWriter::Write(std::string_view payload) {
  RILO_CHECK(fd_.valid()) << "write to closed log " << path_;
  const size_t before = buffer_.size();
  AppendFramedRecord(payload, &buffer_);
  bytes_ += buffer_.size() - before;
  ++records_;
  if (buffer_.size() >= options_.buffer_bytes) WriteOut();
  if (std::chrono::steady_clock::now() - last_sync_ >= options_.sync_interval) Sync();
}

void RecordWriter::WriteOut() {
  WriteAll(fd_.get(), buffer_.data(), buffer_.size(), path_);
  buffer_.clear();
}

void RecordWriter::Sync() {
  RILO_CHECK(fd_.valid()) << "sync of closed log " << path_;
  WriteOut();
  if (::fsync(fd_.get()) != 0) throw IoError(ErrnoMessage("cannot fsync", path_, errno));
  last_sync_ = std::chrono::steady_clock::now();
}

void RecordWriter::Close() {
  if (!fd_.valid()) return;
  Sync();
  if (fd_.Close() != 0) throw IoError(ErrnoMessage("cannot close", path_, errno));
  SyncParentDirectory(path_);
}

// ---------------------------------------------------------------------------------------------
// Reading

std::unique_ptr<ByteSource> OpenFileSource(const std::string& path) {
  return std::make_unique<FileSource>(path);
}

std::unique_ptr<ByteSource> MakeMemorySource(std::string_view data, std::string name) {
  return std::make_unique<MemorySource>(data, std::move(name));
}

std::string ReadProblem::Describe() const {
  std::string s = std::string(KindName(kind)) + " at offset " + std::to_string(offset);
  if (!detail.empty()) s += " (" + detail + ")";
  return s + ", " + std::to_string(bytes) + " bytes dropped";
}

std::string ReadReport::Summary() const {
  std::string s = std::to_string(records) + " records";
  if (clean()) return s + ", no damage";
  // Each damaged stretch cost at least one record; how many more it held cannot be known.
  s += ", " + std::to_string(problem_count) + " damaged stretches (at least " +
       std::to_string(problem_count) + (problem_count == 1 ? " record" : " records") + " lost)";
  if (torn_tail_bytes > 0) s += ", torn tail of " + std::to_string(torn_tail_bytes) + " bytes";
  if (corrupt_bytes > 0) s += ", " + std::to_string(corrupt_bytes) + " corrupt bytes skipped";
  return s;
}

RecordFormatError::RecordFormatError(const std::string& source, const ReadProblem& problem)
    : DataError(source + ": " + problem.Describe()), problem_(problem) {}

RecordReader::RecordReader(std::unique_ptr<ByteSource> source, RecordReaderOptions options)
    : source_(std::move(source)), options_(options) {
  RILO_CHECK(source_ != nullptr);
  buffer_.resize(std::max<size_t>(options_.buffer_bytes, kRecordHeaderBytes));
}

RecordReader RecordReader::OpenFile(const std::string& path, RecordReaderOptions options) {
  return RecordReader(OpenFileSource(path), options);
}

bool RecordReader::Fill(size_t size) {
  if (available() >= size) return true;
  if (eof_) return false;
  if (pos_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + pos_, available());
    buffer_offset_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  // Only reached with a size already checked against max_record_bytes.
  if (buffer_.size() < size) buffer_.resize(size);
  while (end_ < size && !eof_) {
    const size_t n = source_->Read(buffer_.data() + end_, buffer_.size() - end_);
    if (n == 0) eof_ = true;
    end_ += n;
  }
  return end_ >= size;
}

void RecordReader::AddProblem(ReadProblem::Kind kind, uint64_t offset, uint64_t bytes,
                              std::string detail) {
  ReadProblem problem{kind, offset, bytes, std::move(detail)};
  if (options_.mode == ReadMode::kStrict) throw RecordFormatError(source_->name(), problem);
  ++report_.problem_count;
  if (kind == ReadProblem::Kind::kTornTail) {
    report_.torn_tail_bytes += bytes;
  } else {
    report_.corrupt_bytes += bytes;
  }
  if (report_.problems.size() < ReadReport::kMaxListedProblems) {
    report_.problems.push_back(std::move(problem));
  }
}

void RecordReader::EndResync() {
  resyncing_ = false;
  AddProblem(resync_kind_, resync_start_, offset() - resync_start_);
}

bool RecordReader::Next(std::string_view* payload) {
  while (true) {
    if (!Fill(kRecordHeaderBytes)) {
      if (resyncing_) {
        pos_ = end_;
        EndResync();
      } else if (available() > 0) {
        const uint64_t rest = available();
        const uint64_t at = offset();
        pos_ = end_;
        AddProblem(ReadProblem::Kind::kTornTail, at, rest);
      }
      return false;
    }
    const char* header = buffer_.data() + pos_;
    const uint64_t length = LoadU64(header);
    const bool length_ok = crc32c::Unmask(LoadU32(header + 8)) == crc32c::Value(header, 8);
    if (!length_ok || length > options_.max_record_bytes) {
      // Not the start of a record: look for the next one a byte further on.
      if (!resyncing_) {
        const auto kind =
            length_ok ? ReadProblem::Kind::kOversizedLength : ReadProblem::Kind::kBadLengthChecksum;
        if (options_.mode == ReadMode::kStrict) {
          AddProblem(kind, offset(), kRecordHeaderBytes,
                     length_ok ? "declared length " + std::to_string(length) + " > cap " +
                                     std::to_string(options_.max_record_bytes)
                               : std::string());  // throws
        }
        resyncing_ = true;
        resync_start_ = offset();
        resync_kind_ = kind;
      }
      ++pos_;
      continue;
    }
    const size_t total = kRecordHeaderBytes + static_cast<size_t>(length) + kRecordFooterBytes;
    if (!Fill(total)) {
      if (resyncing_) {  // a chance match of a length field; keep scanning
        ++pos_;
        continue;
      }
      // A length that points past the end: a record cut by a crash (a torn tail), or a
      // damaged length that happens to pass its checksum with whole records after it. Scan
      // on for those; if none comes, it was the tail after all.
      if (options_.mode == ReadMode::kStrict) {
        AddProblem(ReadProblem::Kind::kTornTail, offset(), available());  // throws
      }
      resyncing_ = true;
      resync_start_ = offset();
      resync_kind_ = ReadProblem::Kind::kTornTail;
      ++pos_;
      continue;
    }
    const char* record = buffer_.data() + pos_;
    const char* data = record + kRecordHeaderBytes;
    const bool payload_ok = crc32c::Unmask(LoadU32(data + length)) == crc32c::Value(data, length);
    if (!payload_ok) {
      if (resyncing_) {
        ++pos_;
        continue;
      }
      const uint64_t at = offset();
      pos_ += total;
      AddProblem(ReadProblem::Kind::kBadPayloadChecksum, at, total);
      continue;
    }
    if (resyncing_) {
      if (resync_kind_ == ReadProblem::Kind::kTornTail) {
        resync_kind_ = ReadProblem::Kind::kLengthPastEnd;
      }
      EndResync();
    }
    record_offset_ = offset();
    *payload = std::string_view(data, static_cast<size_t>(length));
    pos_ += total;
    ++report_.records;
    report_.record_bytes += total;
    return true;
  }
}

}  // namespace rilo
