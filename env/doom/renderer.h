// First-person pictures of the level, as a raycaster draws them, but by projecting walls: each
// frame transforms the level's walls into the view (back faces dropped: only fronts are ever
// seen from inside), clips them at a near plane, and keeps per column the nearest wall the
// column's ray hits. Walls span floor 0 to ceiling 128 seen from eye height 41; each is its
// texture's mean colour, floor and ceiling FLAT1_1's, all darkened with distance (light
// 1 - z / 640, at least 0.25) so that depth shows; the vest is a green 32x16 billboard.
// The view is 90 degrees wide; rows are scaled as in the engine's 4:3 picture, so 160x120 has
// square pixels and 42x42 is that picture squeezed, as Pathak's resize makes it.
// Thread safety: one Renderer per thread (it keeps per-column scratch).
#ifndef RILO_ENV_DOOM_RENDERER_H_
#define RILO_ENV_DOOM_RENDERER_H_

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "env/doom/level.h"

namespace rilo::env::doom {

struct Pose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double angle = 0.0;  // degrees, 0 = east, counter-clockwise
};

inline constexpr int kMinFrameSide = 8;
inline constexpr int kMaxFrameSide = 1024;
inline constexpr Rgb kVestColour{40, 176, 48};

class Renderer {
 public:
  // `level` must outlive the renderer. Throws InputError for a side outside
  // [kMinFrameSide, kMaxFrameSide].
  Renderer(const Level& level, int width, int height);

  // Draws the view from `pose` into `rgb`: height x width pixels, row-major, 3 bytes each.
  void Render(const Pose& pose, uint8_t* rgb);

  int width() const { return width_; }
  int height() const { return height_; }
  // After Render: per column, the depth (distance along the view direction) of the wall its
  // ray meets, and that wall's index in level.walls (-1: none, which inside the level means a
  // ray that left through a gap in the data).
  std::span<const float> column_depth() const { return depth_; }
  std::span<const int> column_wall() const { return wall_; }
  // Whether the vest was drawn in the last frame.
  bool vest_visible() const { return vest_visible_; }

  // The light factor at depth z.
  static float Light(float z);

 private:
  // Draws the spans that Render found into `rgb`.
  void Fill(uint8_t* rgb) const;

  const Level& level_;
  int width_;
  int height_;
  float focal_x_;
  float focal_y_;
  std::vector<float> slope_;         // per column: x / z of its ray through the pixel centre
  std::vector<uint8_t> background_;  // the frame with floor and ceiling only, shaded
  std::vector<float> depth_;
  std::vector<int> wall_;
  // Per byte of a row (3 per column): the column's first wall row, its first row below the
  // wall, and the wall's shaded colour.
  std::vector<int16_t> top_;
  std::vector<int16_t> bottom_;
  std::vector<uint8_t> colour_;
  bool vest_visible_ = false;
};

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_RENDERER_H_
