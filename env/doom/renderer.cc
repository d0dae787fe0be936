#include "env/doom/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "common/error.h"

namespace rilo::env::doom {
namespace {

constexpr float kNear = 1.0f;  // walls nearer than this along the view are clipped
constexpr float kVestHalfWidth = 16.0f;
constexpr float kVestHeight = 16.0f;
// The engine's picture is 4:3; its rows cover tan(half the vertical view) = 0.75.
constexpr float kVerticalHalfTan = 0.75f;

uint8_t Shade(uint8_t value, float light) {
  return static_cast<uint8_t>(std::lround(static_cast<float>(value) * light));
}

int FirstRowAtOrBelow(float v, int height) {
  return std::clamp(static_cast<int>(std::ceil(v - 0.5f)), 0, height);
}

}  // namespace

float Renderer::Light(float z) { return std::clamp(1.0f - z / 640.0f, 0.25f, 1.0f); }

Renderer::Renderer(const Level& level, int width, int height)
    : level_(level), width_(width), height_(height) {
  for (const auto& [name, side] : {std::pair{"width", width}, std::pair{"height", height}}) {
    if (side < kMinFrameSide || side > kMaxFrameSide) {
      throw InputError(std::string("frame ") + name + " " + std::to_string(side) + " is outside " +
                       std::to_string(kMinFrameSide) + " to " + std::to_string(kMaxFrameSide));
    }
  }
  focal_x_ = static_cast<float>(width_) / 2.0f;  // 90 degrees wide
  focal_y_ = static_cast<float>(height_) / 2.0f / kVerticalHalfTan;
  const auto columns = static_cast<size_t>(width_);
  slope_.resize(columns);
  for (int c = 0; c < width_; ++c) {
    slope_[static_cast<size_t>(c)] = (static_cast<float>(c) + 0.5f - focal_x_) / focal_x_;
  }
  background_.resize(static_cast<size_t>(height_) * width_ * 3);
  const float horizon = static_cast<float>(height_) / 2.0f;
  for (int r = 0; r < height_; ++r) {
    const float v = static_cast<float>(r) + 0.5f - horizon;  // rows below the horizon: > 0
    const float z = v > 0.0f ? focal_y_ * static_cast<float>(kEyeHeight) / v
                             : focal_y_ * static_cast<float>(kCeilingHeight - kEyeHeight) / -v;
    const float light = Light(z);
    const uint8_t shaded[3] = {Shade(level_.flat_colour.r, light),
                               Shade(level_.flat_colour.g, light),
                               Shade(level_.flat_colour.b, light)};
    uint8_t* px = &background_[static_cast<size_t>(r) * width_ * 3];
    for (int c = 0; c < width_ * 3; ++c) px[c] = shaded[c % 3];
  }
  depth_.resize(columns);
  wall_.resize(columns);
  top_.resize(columns * 3);
  bottom_.resize(columns * 3);
  colour_.resize(columns * 3);
}

// Row by row, each byte is its column's wall colour or the background's: a masked select over
// bytes, which GCC vectorizes at -O3 (CMakeLists.txt builds this file so). A per-pixel select
// of 3-byte colours did not vectorize and drew 160x120 at less than half the speed
// (rilo_bench BM_DoomRender measures it).
void Renderer::Fill(uint8_t* rgb) const {
  const size_t bytes = static_cast<size_t>(width_) * 3;
  const int16_t* __restrict top = top_.data();
  const int16_t* __restrict bottom = bottom_.data();
  const uint8_t* __restrict colour = colour_.data();
  for (int row = 0; row < height_; ++row) {
    const auto r = static_cast<int16_t>(row);
    const uint8_t* __restrict background = &background_[static_cast<size_t>(row) * bytes];
    uint8_t* __restrict out = rgb + static_cast<size_t>(row) * bytes;
    for (size_t j = 0; j < bytes; ++j) {
      const uint8_t wall = ((top[j] <= r) & (r < bottom[j])) ? 0xff : 0;
      out[j] = static_cast<uint8_t>((colour[j] & wall) | (background[j] & ~wall));
    }
  }
}

void Renderer::Render(const Pose& pose, uint8_t* rgb) {
  const double radians = pose.angle * std::numbers::pi / 180.0;
  const Eigen::Vector2d forward(std::cos(radians), std::sin(radians));
  const Eigen::Vector2d right(forward.y(), -forward.x());
  const Eigen::Vector2d& eye = pose.position;
  std::fill(depth_.begin(), depth_.end(), std::numeric_limits<float>::infinity());
  std::fill(wall_.begin(), wall_.end(), -1);

  // The nearest wall per column.
  const int num_walls = static_cast<int>(level_.walls.size());
  for (int w = 0; w < num_walls; ++w) {
    const Wall& wall = level_.walls[static_cast<size_t>(w)];
    const Eigen::Vector2d along = wall.b - wall.a;
    const Eigen::Vector2d to_eye = eye - wall.a;
    if (along.x() * to_eye.y() - along.y() * to_eye.x() >= 0.0) continue;  // back or edge-on
    const Eigen::Vector2d ra = wall.a - eye;
    const Eigen::Vector2d rb = wall.b - eye;
    float xa = static_cast<float>(ra.dot(right));
    float za = static_cast<float>(ra.dot(forward));
    float xb = static_cast<float>(rb.dot(right));
    float zb = static_cast<float>(rb.dot(forward));
    if (za < kNear && zb < kNear) continue;
    if (za < kNear) {
      const float k = (kNear - za) / (zb - za);
      xa += k * (xb - xa);
      za = kNear;
    } else if (zb < kNear) {
      const float k = (kNear - zb) / (za - zb);
      xb += k * (xa - xb);
      zb = kNear;
    }
    const float ua = focal_x_ + focal_x_ * xa / za;
    const float ub = focal_x_ + focal_x_ * xb / zb;
    if (!(ua < ub)) continue;
    const int c0 = std::max(0, static_cast<int>(std::ceil(ua - 0.5f)));
    const int c1 = std::min(width_, static_cast<int>(std::ceil(ub - 0.5f)));
    const float dx = xb - xa;
    const float dz = zb - za;
    for (int c = c0; c < c1; ++c) {
      const auto i = static_cast<size_t>(c);
      const float s = slope_[i];
      // The ray x = s z meets the wall at a + k (b - a).
      const float k = std::clamp((s * za - xa) / (dx - s * dz), 0.0f, 1.0f);
      const float z = za + k * dz;
      if (z < depth_[i]) {
        depth_[i] = z;
        wall_[i] = w;
      }
    }
  }

  const float horizon = static_cast<float>(height_) / 2.0f;
  const auto up = static_cast<float>(kCeilingHeight - kEyeHeight);
  const auto down = static_cast<float>(kEyeHeight);
  for (int c = 0; c < width_; ++c) {
    const auto i = static_cast<size_t>(c);
    int16_t top = 0;
    int16_t bottom = 0;  // nothing met: floor and ceiling only
    uint8_t shaded[3] = {0, 0, 0};
    if (wall_[i] >= 0) {
      const float z = depth_[i];
      top = static_cast<int16_t>(FirstRowAtOrBelow(horizon - focal_y_ * up / z, height_));
      bottom = static_cast<int16_t>(FirstRowAtOrBelow(horizon + focal_y_ * down / z, height_));
      const Rgb& colour = level_.walls[static_cast<size_t>(wall_[i])].colour;
      const float light = Light(z);
      shaded[0] = Shade(colour.r, light);
      shaded[1] = Shade(colour.g, light);
      shaded[2] = Shade(colour.b, light);
    }
    for (size_t k = 0; k < 3; ++k) {
      top_[i * 3 + k] = top;
      bottom_[i * 3 + k] = bottom;
      colour_[i * 3 + k] = shaded[k];
    }
  }

  Fill(rgb);

  // The vest, where it is nearer than the wall behind it.
  vest_visible_ = false;
  const Eigen::Vector2d rv = level_.vest - eye;
  const auto zv = static_cast<float>(rv.dot(forward));
  if (zv < kNear) return;
  const auto xv = static_cast<float>(rv.dot(right));
  const int c0 = std::max(
      0, static_cast<int>(std::ceil(focal_x_ + focal_x_ * (xv - kVestHalfWidth) / zv - 0.5f)));
  const int c1 = std::min(
      width_, static_cast<int>(std::ceil(focal_x_ + focal_x_ * (xv + kVestHalfWidth) / zv - 0.5f)));
  const int r0 = FirstRowAtOrBelow(horizon + focal_y_ * (down - kVestHeight) / zv, height_);
  const int r1 = FirstRowAtOrBelow(horizon + focal_y_ * down / zv, height_);
  const float light = Light(zv);
  const uint8_t vest[3] = {Shade(kVestColour.r, light), Shade(kVestColour.g, light),
                           Shade(kVestColour.b, light)};
  for (int c = c0; c < c1; ++c) {
    if (!(zv < depth_[static_cast<size_t>(c)])) continue;
    for (int r = r0; r < r1; ++r) {
      uint8_t* px = rgb + (static_cast<size_t>(r) * width_ + c) * 3;
      px[0] = vest[0];
      px[1] = vest[1];
      px[2] = vest[2];
      vest_visible_ = true;
    }
  }
}

}  // namespace rilo::env::doom
