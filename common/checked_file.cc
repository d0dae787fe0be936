#include "common/checked_file.h"

#include <cstdint>
#include <cstring>

#include "common/crc32c.h"
#include "common/error.h"
#include "common/file_util.h"
#include "common/record_io.h"

namespace rilo {

std::string FrameCheckedPayload(std::string_view payload) {
  std::string framed;
  framed.reserve(payload.size() + kRecordHeaderBytes + kRecordFooterBytes);
  AppendFramedRecord(payload, &framed);
  return framed;
}

void WriteCheckedFileAtomically(const std::string& path, std::string_view payload) {
  WriteFileAtomically(path, FrameCheckedPayload(payload));
}

std::string UnframeCheckedPayload(const std::string& name, std::string bytes,
                                  const std::function<bool(std::string_view)>& unframed_format) {
  auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  bool framed = bytes.size() >= kRecordHeaderBytes;
  uint64_t length = 0;
  if (framed) {
    std::memcpy(&length, bytes.data(), 8);
    framed = crc32c::Unmask(u32(8)) == crc32c::Value(bytes.data(), 8);
  }
  if (!framed) {
    if (unframed_format && unframed_format(bytes)) return bytes;
    throw DataError(name + " is damaged or not a rilo file: its length field fails its checksum (" +
                    std::to_string(bytes.size()) + " bytes)");
  }
  const uint64_t expected = kRecordHeaderBytes + length + kRecordFooterBytes;
  if (length > bytes.size() || bytes.size() != expected) {
    throw DataError(name + " is cut or padded: " + std::to_string(bytes.size()) +
                    " bytes where its header promises " + std::to_string(expected));
  }
  const uint32_t stored = crc32c::Unmask(u32(kRecordHeaderBytes + length));
  if (stored != crc32c::Value(bytes.data() + kRecordHeaderBytes, length)) {
    throw DataError(name + " is damaged: its contents fail their checksum");
  }
  bytes.resize(kRecordHeaderBytes + length);
  bytes.erase(0, kRecordHeaderBytes);
  return bytes;
}

std::string ReadCheckedFile(const std::string& path,
                            const std::function<bool(std::string_view)>& unframed_format) {
  return UnframeCheckedPayload(path, ReadFileToString(path), unframed_format);
}

}  // namespace rilo
