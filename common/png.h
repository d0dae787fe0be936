// Encodes 8-bit RGB images as PNG (zlib-compressed), for map pictures and plots.
// Thread-safe: pure functions.
#ifndef RILO_COMMON_PNG_H_
#define RILO_COMMON_PNG_H_

#include <cstdint>
#include <string>
#include <vector>

namespace rilo {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // row-major, 3 bytes per pixel

  RgbImage(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w) * h * 3, 255) {}
  void Fill(int x0, int y0, int x1, int y1, uint32_t rgb);  // [x0, x1) x [y0, y1), clipped
};

std::string EncodePng(const RgbImage& image);

}  // namespace rilo

#endif  // RILO_COMMON_PNG_H_
