#include "common/png.h"

#include <zlib.h>

#include <algorithm>

#include "common/check.h"

namespace rilo {
namespace {

void AppendU32BigEndian(uint32_t v, std::string* out) {
  out->push_back(static_cast<char>(v >> 24));
  out->push_back(static_cast<char>(v >> 16));
  out->push_back(static_cast<char>(v >> 8));
  out->push_back(static_cast<char>(v));
}

void AppendChunk(const char type[4], const std::string& data, std::string* out) {
  AppendU32BigEndian(static_cast<uint32_t>(data.size()), out);
  const size_t start = out->size();
  out->append(type, 4);
  out->append(data);
  const auto* p = reinterpret_cast<const Bytef*>(out->data() + start);
  AppendU32BigEndian(static_cast<uint32_t>(crc32(0, p, static_cast<uInt>(data.size() + 4))), out);
}

}  // namespace

void RgbImage::Fill(int x0, int y0, int x1, int y1, uint32_t rgb) {
  x0 = std::clamp(x0, 0, width);
  x1 = std::clamp(x1, 0, width);
  y0 = std::clamp(y0, 0, height);
  y1 = std::clamp(y1, 0, height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      uint8_t* p = &pixels[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = static_cast<uint8_t>(rgb >> 16);
      p[1] = static_cast<uint8_t>(rgb >> 8);
      p[2] = static_cast<uint8_t>(rgb);
    }
  }
}

std::string EncodePng(const RgbImage& image) {
  RILO_CHECK(image.width > 0 && image.height > 0);
  // Each scanline starts with filter type 0 (none).
  std::string raw;
  const size_t stride = static_cast<size_t>(image.width) * 3;
  raw.reserve((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(&image.pixels[y * stride]), stride);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  const int rc = compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                           reinterpret_cast<const Bytef*>(raw.data()),
                           static_cast<uLong>(raw.size()), Z_BEST_COMPRESSION);
  RILO_CHECK_EQ(rc, Z_OK);
  packed.resize(packed_size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  AppendU32BigEndian(static_cast<uint32_t>(image.width), &ihdr);
  AppendU32BigEndian(static_cast<uint32_t>(image.height), &ihdr);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit, RGB, deflate, no filter, no interlace
  AppendChunk("IHDR", ihdr, &png);
  AppendChunk("IDAT", packed, &png);
  AppendChunk("IEND", "", &png);
  return png;
}

}  // namespace rilo
