#include "env/doom/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "env/doom/distance_field.h"

namespace rilo::env::doom {
namespace {

// The depth along the view at which column c's ray first meets a wall, found by intersecting
// the ray with every wall: the renderer's answer, worked out the slow way.
double RayDepth(const Level& level, const Pose& pose, int width, int c, int* wall_index) {
  const double radians = pose.angle * std::numbers::pi / 180.0;
  const Eigen::Vector2d forward(std::cos(radians), std::sin(radians));
  const Eigen::Vector2d right(forward.y(), -forward.x());
  const double slope = (c + 0.5 - width / 2.0) / (width / 2.0);
  const Eigen::Vector2d d = forward + slope * right;  // one unit of depth per unit of t
  double best = std::numeric_limits<double>::infinity();
  *wall_index = -1;
  for (size_t w = 0; w < level.walls.size(); ++w) {
    const Eigen::Vector2d e = level.walls[w].b - level.walls[w].a;
    const Eigen::Vector2d q = level.walls[w].a - pose.position;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (den == 0.0) continue;
    const double t = (q.x() * e.y() - q.y() * e.x()) / den;
    const double u = (q.x() * d.y() - q.y() * d.x()) / den;
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) {
      best = t;
      *wall_index = static_cast<int>(w);
    }
  }
  return best;
}

std::vector<uint8_t> Frame(const Renderer& r) {
  return std::vector<uint8_t>(static_cast<size_t>(r.width()) * r.height() * 3);
}

const uint8_t* Pixel(const std::vector<uint8_t>& frame, int width, int row, int col) {
  return &frame[(static_cast<size_t>(row) * width + col) * 3];
}

TEST(RendererTest, DepthMatchesTheGeometryAtRandomPoses) {
  const Level& level = MyWayHome();
  const DistanceField& field = MyWayHomeDistances();
  Renderer renderer(level, 160, 120);
  std::vector<uint8_t> frame = Frame(renderer);
  Rng rng(3);
  int poses = 0;
  while (poses < 300) {
    const Pose pose{
        level.min + (level.max - level.min)
                        .cwiseProduct(Eigen::Vector2d(rng.UniformDouble(), rng.UniformDouble())),
        360.0 * rng.UniformDouble()};
    if (level.BoxHitsWall(pose.position) || !std::isfinite(field.At(pose.position))) continue;
    ++poses;
    renderer.Render(pose, frame.data());
    for (int c = 0; c < 160; ++c) {
      int wall = -1;
      const double expected = RayDepth(level, pose, 160, c, &wall);
      ASSERT_TRUE(std::isfinite(expected));  // the level is closed
      const double depth = renderer.column_depth()[static_cast<size_t>(c)];
      ASSERT_NEAR(depth, expected, 1e-3 * expected + 1e-3)
          << "pose " << pose.position.transpose() << " @ " << pose.angle << ", column " << c;
    }
  }
}

// Room 0 spans x 160..320, y -256..-96; its spawn spot is at (240, -176).
TEST(RendererTest, AWallStraightAheadAndItsRows) {
  const Level& level = MyWayHome();
  Renderer renderer(level, 160, 120);
  std::vector<uint8_t> frame = Frame(renderer);
  // North: the wall y = -96 is 80 ahead, square to the view, so every column's depth is 80.
  renderer.Render({{240, -176}, 90.0}, frame.data());
  for (float depth : renderer.column_depth()) ASSERT_NEAR(depth, 80.0f, 1e-3f);
  // 160x120 has square pixels (focal 80): the wall runs from above the picture to row
  // 60 + 80 * 41 / 80 = 101, then the floor.
  const float light = Renderer::Light(80.0f);
  const uint8_t* wall = Pixel(frame, 160, 100, 80);
  EXPECT_EQ(wall[0], std::lround(54 * light));  // BIGDOOR2 (54, 53, 52)
  EXPECT_EQ(wall[1], std::lround(53 * light));
  EXPECT_EQ(wall[2], std::lround(52 * light));
  const uint8_t* floor = Pixel(frame, 160, 101, 80);
  const float floor_light = Renderer::Light(80.0f * 41.0f / 41.5f);  // row 101's centre
  EXPECT_EQ(floor[0], std::lround(64 * floor_light));                // FLAT1_1 (64, 46, 26)
  // East: through room 0's doorway, the corridor and room 1's doorway into room 3, whose
  // east wall (x = 768) is 528 ahead in the middle columns.
  renderer.Render({{240, -176}, 0.0}, frame.data());
  EXPECT_NEAR(renderer.column_depth()[79], 528.0f, 1e-3f);
  EXPECT_NEAR(renderer.column_depth()[80], 528.0f, 1e-3f);
  EXPECT_EQ(level.walls[static_cast<size_t>(renderer.column_wall()[80])].texture, "COMP01");
}

TEST(RendererTest, ACornerSitsOnItsColumn) {
  const Level& level = MyWayHome();
  Renderer renderer(level, 160, 120);
  std::vector<uint8_t> frame = Frame(renderer);
  // Facing north-east from (240, -176), room 0's corner (320, -96) is straight ahead: the
  // north wall fills the left half of the picture, the east wall the right.
  renderer.Render({{240, -176}, 45.0}, frame.data());
  const auto wall_at = [&](int c) {
    return level.walls[static_cast<size_t>(renderer.column_wall()[static_cast<size_t>(c)])];
  };
  EXPECT_EQ(wall_at(79).a.y(), -96.0);
  EXPECT_EQ(wall_at(79).b.y(), -96.0);
  EXPECT_EQ(wall_at(80).a.x(), 320.0);
  EXPECT_EQ(wall_at(80).b.x(), 320.0);
  const double corner = 80.0 * std::sqrt(2.0);
  EXPECT_NEAR(renderer.column_depth()[79], corner, 2.0);
  EXPECT_NEAR(renderer.column_depth()[80], corner, 2.0);
  // From inside the room the corner is the farthest wall point in view (column 0 looks
  // north at the north wall; column 100 at the east wall above its doorway, which the
  // columns from 114 on look through).
  EXPECT_LT(renderer.column_depth()[0], corner - 40.0);
  EXPECT_LT(renderer.column_depth()[100], corner - 10.0);
  EXPECT_GT(renderer.column_depth()[159], 300.0);
}

TEST(RendererTest, TheVestShowsWhereItIsInSight) {
  const Level& level = MyWayHome();
  Renderer renderer(level, 42, 42);
  std::vector<uint8_t> frame = Frame(renderer);
  renderer.Render({{1040, -290}, 270.0}, frame.data());  // in the alcove, facing south
  EXPECT_TRUE(renderer.vest_visible());
  const uint8_t* px = Pixel(frame, 42, 35, 21);         // rows 32 to 39: the vest, 62 ahead
  EXPECT_GT(px[1], px[0] + 40);                         // green
  renderer.Render({{1040, -290}, 90.0}, frame.data());  // facing away
  EXPECT_FALSE(renderer.vest_visible());
  renderer.Render({{1040, -170}, 270.0}, frame.data());  // room 7, through the alcove's door
  EXPECT_TRUE(renderer.vest_visible());
  renderer.Render({{240, -176}, 0.0}, frame.data());  // far away, walls between
  EXPECT_FALSE(renderer.vest_visible());
}

TEST(RendererTest, SamePoseSameBytesAndSizesAreChecked) {
  const Level& level = MyWayHome();
  Renderer a(level, 64, 48);
  Renderer b(level, 64, 48);
  std::vector<uint8_t> fa = Frame(a);
  std::vector<uint8_t> fb = Frame(b);
  a.Render({{700, 50}, 123.4}, fa.data());
  b.Render({{600, -170}, 10.0}, fb.data());
  b.Render({{700, 50}, 123.4}, fb.data());
  EXPECT_EQ(fa, fb);
  EXPECT_THROW(Renderer(level, 4, 48), InputError);
  EXPECT_THROW(Renderer(level, 64, 5000), InputError);
}

}  // namespace
}  // namespace rilo::env::doom
