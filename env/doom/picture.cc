#include "env/doom/picture.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/check.h"

namespace rilo::env::doom {
namespace {

constexpr uint32_t kWallLine = 0x202020;
constexpr uint32_t kPlayer = 0xd02020;
constexpr uint32_t kRay = 0xf0a040;
constexpr uint32_t kSparse = 0xff8c00;
constexpr uint32_t kVerySparse = 0xd000d0;
constexpr uint32_t kSpawn = 0x707070;
constexpr int kMargin = 8;

uint32_t Packed(const Rgb& c) { return (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b; }

// A colour half-way to white, so that even the darkest walls' rooms read as floor.
uint32_t Lightened(const Rgb& c) {
  const auto half = [](uint8_t v) { return static_cast<uint32_t>((v + 255) / 2); };
  return (half(c.r) << 16) | (half(c.g) << 8) | half(c.b);
}

class Canvas {
 public:
  Canvas(const Level& level, double scale, RgbImage& image, int x0)
      : level_(level), scale_(scale), image_(image), x0_(x0) {}

  int X(double x) const {
    return x0_ + kMargin + static_cast<int>(std::lround((x - level_.min.x()) * scale_));
  }
  int Y(double y) const {
    return kMargin + static_cast<int>(std::lround((level_.max.y() - y) * scale_));
  }

  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, uint32_t rgb, int thickness) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() * scale_ * 2)));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
      const int x = X(p.x());
      const int y = Y(p.y());
      image_.Fill(x - thickness / 2, y - thickness / 2, x - thickness / 2 + thickness,
                  y - thickness / 2 + thickness, rgb);
    }
  }

  void Dot(const Eigen::Vector2d& p, int radius, uint32_t rgb) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        if (dx * dx + dy * dy <= radius * radius)
          image_.Fill(X(p.x()) + dx, Y(p.y()) + dy, X(p.x()) + dx + 1, Y(p.y()) + dy + 1, rgb);
      }
    }
  }

  void Ring(const Eigen::Vector2d& p, int radius, uint32_t rgb) {
    for (int a = 0; a < 64; ++a) {
      const double t = a * 2 * std::numbers::pi / 64;
      const int x = X(p.x()) + static_cast<int>(std::lround(radius * std::cos(t)));
      const int y = Y(p.y()) + static_cast<int>(std::lround(radius * std::sin(t)));
      image_.Fill(x, y, x + 2, y + 2, rgb);
    }
  }

 private:
  const Level& level_;
  double scale_;
  RgbImage& image_;
  int x0_;
};

int MapWidth(const Level& level, double scale) {
  return static_cast<int>(std::ceil((level.max.x() - level.min.x()) * scale)) + 2 * kMargin;
}
int MapHeight(const Level& level, double scale) {
  return static_cast<int>(std::ceil((level.max.y() - level.min.y()) * scale)) + 2 * kMargin;
}

void DrawTopDownAt(const Level& level, const Pose& pose, Renderer& renderer, double scale,
                   RgbImage& image, int x0) {
  Canvas canvas(level, scale, image, x0);
  for (const Sector& sector : level.sectors) {
    Rgb tint = level.flat_colour;
    for (const Wall& wall : level.walls) {
      if (wall.sector == sector.id) tint = wall.colour;
    }
    image.Fill(canvas.X(sector.min.x()), canvas.Y(sector.max.y()), canvas.X(sector.max.x()),
               canvas.Y(sector.min.y()), Lightened(tint));
  }
  // Sector 16's box is larger than its L-shaped floor: its walls are drawn over it anyway.
  for (const Wall& wall : level.walls) canvas.Line(wall.a, wall.b, kWallLine, 2);
  for (const Spawn& spawn : level.spawns) canvas.Dot(spawn.position, 1, kSpawn);
  canvas.Ring(level.SpawnOf(10).position, 6, kSparse);
  canvas.Ring(level.SpawnOf(15).position, 6, kVerySparse);
  canvas.Dot(level.vest, 4, Packed(kVestColour));
  // The view cone: every eighth column's ray, to the wall it meets.
  std::vector<uint8_t> frame(static_cast<size_t>(renderer.width()) * renderer.height() * 3);
  renderer.Render(pose, frame.data());
  const double radians = pose.angle * std::numbers::pi / 180.0;
  const Eigen::Vector2d forward(std::cos(radians), std::sin(radians));
  const Eigen::Vector2d right(forward.y(), -forward.x());
  const int w = renderer.width();
  for (int c = 0; c < w; c += std::max(1, w / 16)) {
    const float depth = renderer.column_depth()[static_cast<size_t>(c)];
    if (!std::isfinite(depth)) continue;
    const double slope = (c + 0.5 - w / 2.0) / (w / 2.0);
    canvas.Line(pose.position, pose.position + depth * (forward + slope * right), kRay, 1);
  }
  canvas.Dot(pose.position, 4, kPlayer);
  canvas.Line(pose.position, pose.position + 24.0 * forward, kPlayer, 2);
}

}  // namespace

RgbImage DrawTopDown(const Level& level, const Pose& pose, Renderer& renderer, double scale) {
  RgbImage image(MapWidth(level, scale), MapHeight(level, scale));
  DrawTopDownAt(level, pose, renderer, scale, image, 0);
  return image;
}

RgbImage DrawView(const Level& level, const Pose& pose, Renderer& renderer, int zoom) {
  const double scale = 1.0 / 3;
  const int frame_width = renderer.width() * zoom;
  const int frame_height = renderer.height() * zoom;
  RgbImage image(frame_width + kMargin * 2 + MapWidth(level, scale),
                 std::max(frame_height + 2 * kMargin, MapHeight(level, scale)));
  std::vector<uint8_t> frame(static_cast<size_t>(renderer.width()) * renderer.height() * 3);
  renderer.Render(pose, frame.data());
  for (int y = 0; y < frame_height; ++y) {
    for (int x = 0; x < frame_width; ++x) {
      const uint8_t* src =
          &frame[(static_cast<size_t>(y / zoom) * renderer.width() + x / zoom) * 3];
      uint8_t* dst =
          &image.pixels[(static_cast<size_t>(y + kMargin) * image.width + x + kMargin) * 3];
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  }
  DrawTopDownAt(level, pose, renderer, scale, image, frame_width + kMargin * 2);
  return image;
}

RgbImage DrawEpisode(const Level& level, std::span<const Pose> poses, Renderer& renderer, int every,
                     int per_row) {
  RILO_CHECK(!poses.empty() && every > 0 && per_row > 0);
  std::vector<size_t> shown;
  for (size_t s = 0; s < poses.size(); s += static_cast<size_t>(every)) shown.push_back(s);
  if (shown.back() != poses.size() - 1) shown.push_back(poses.size() - 1);
  const double scale = 1.0 / 3;
  const int cell_width = renderer.width() + kMargin;
  const int cell_height = renderer.height() + kMargin;
  const int rows = static_cast<int>((shown.size() + static_cast<size_t>(per_row) - 1) /
                                    static_cast<size_t>(per_row));
  const int map_height = MapHeight(level, scale);
  RgbImage image(std::max(MapWidth(level, scale), kMargin + per_row * cell_width),
                 map_height + rows * cell_height + kMargin);
  DrawTopDownAt(level, poses.back(), renderer, scale, image, 0);
  Canvas canvas(level, scale, image, 0);
  for (size_t s = 1; s < poses.size(); ++s)
    canvas.Line(poses[s - 1].position, poses[s].position, kPlayer, 2);
  std::vector<uint8_t> frame(static_cast<size_t>(renderer.width()) * renderer.height() * 3);
  for (size_t i = 0; i < shown.size(); ++i) {
    renderer.Render(poses[shown[i]], frame.data());
    const int x0 = kMargin + static_cast<int>(i % static_cast<size_t>(per_row)) * cell_width;
    const int y0 = map_height + static_cast<int>(i / static_cast<size_t>(per_row)) * cell_height;
    for (int y = 0; y < renderer.height(); ++y) {
      std::copy_n(&frame[static_cast<size_t>(y) * renderer.width() * 3],
                  static_cast<size_t>(renderer.width()) * 3,
                  &image.pixels[(static_cast<size_t>(y0 + y) * image.width + x0) * 3]);
    }
  }
  return image;
}

}  // namespace rilo::env::doom
