// Files that must be read back whole or not at all (checkpoints, policy snapshots): the file
// is exactly one record in the log framing of common/record_io.h (length and its CRC32C,
// payload, payload CRC32C), written atomically. Reading checks both checksums and the size,
// so a flipped byte or a cut file is reported instead of loaded.
// Thread safety: pure functions over the file system.
#ifndef RILO_COMMON_CHECKED_FILE_H_
#define RILO_COMMON_CHECKED_FILE_H_

#include <functional>
#include <string>
#include <string_view>

namespace rilo {

// Replaces `path` atomically with the framed `payload`. Throws IoError.
void WriteCheckedFileAtomically(const std::string& path, std::string_view payload);

// Frames `payload` as WriteCheckedFileAtomically stores it.
std::string FrameCheckedPayload(std::string_view payload);

// The payload of a checked file's bytes. `name` names the source in errors. A file without
// the framing is returned as it is when `unframed_format(bytes)` recognizes the format that
// rilo wrote before checked files (no checksum to verify then); otherwise refused.
// Throws InputError naming the source and what is wrong.
std::string UnframeCheckedPayload(
    const std::string& name, std::string bytes,
    const std::function<bool(std::string_view)>& unframed_format = {});

// ReadFileToString + UnframeCheckedPayload. Throws IoError or InputError.
std::string ReadCheckedFile(const std::string& path,
                            const std::function<bool(std::string_view)>& unframed_format = {});

}  // namespace rilo

#endif  // RILO_COMMON_CHECKED_FILE_H_
