// The "my way home" level (ViZDoom's my_way_home, as Pathak et al. 2017 and the paper use it)
// as data: its walls, doorways, rooms, spawn spots and the vest, parsed once from the CSV files
// under env/doom/data that the build compiles in, and the geometry queries the physics, the
// distance field and the renderer share. Units are Doom map units; y points north; angles are
// degrees, 0 = east, counter-clockwise.
// Thread safety: MyWayHome() builds its value once (a thread-safe static) and never changes it.
#ifndef RILO_ENV_DOOM_LEVEL_H_
#define RILO_ENV_DOOM_LEVEL_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rilo::env::doom {

// The engine's sizes (data/README.md and the level's own facts).
inline constexpr double kPlayerRadius = 16.0;  // the player is a square of side 32
inline constexpr double kVestReach = 36.0;     // touched when |dx| < 36 and |dy| < 36
inline constexpr double kFloorHeight = 0.0;
inline constexpr double kCeilingHeight = 128.0;
inline constexpr double kEyeHeight = 41.0;  // the player's view height above the floor

struct Rgb {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
};

// A blocking wall. All walls of this level are axis-aligned. Its front (the right-hand side of
// a -> b) faces into `sector`; nothing inside the level sees its back.
struct Wall {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  int sector = 0;
  std::string texture;
  Rgb colour;  // the texture's mean colour
};

// An open doorway between two sectors (nothing is drawn, nothing blocks).
struct Portal {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  int front_sector = 0;
  int back_sector = 0;
};

struct Spawn {
  int tid = 0;
  Eigen::Vector2d position;
  int sector = 0;
};

// A room or corridor: its bounding box (sector 16, the L-shaped dead end, is smaller than its
// box) and wall texture.
struct Sector {
  int id = 0;
  Eigen::Vector2d min;
  Eigen::Vector2d max;
  std::string texture;
};

struct Level {
  std::vector<Wall> walls;
  std::vector<Portal> portals;
  std::vector<Sector> sectors;
  std::vector<Spawn> spawns;  // ordered by tid
  Eigen::Vector2d vest;
  Rgb flat_colour;      // the floor's and the ceiling's texture (FLAT1_1)
  Eigen::Vector2d min;  // bounding box of every wall
  Eigen::Vector2d max;

  // Whether the player's square centred on `p` overlaps a wall; touching is not overlapping,
  // as in the engine.
  bool BoxHitsWall(const Eigen::Vector2d& p) const;
  // Whether the open segment p -> q crosses or touches a wall (tests, the distance field).
  bool SegmentHitsWall(const Eigen::Vector2d& p, const Eigen::Vector2d& q) const;
  // Whether a player centred on `p` touches the vest.
  bool TouchesVest(const Eigen::Vector2d& p) const;
  // The spawn spot with this tid; throws InputError naming the tid and the range.
  const Spawn& SpawnOf(int tid) const;
  // The first sector whose box holds `p`, or -1.
  int SectorAt(const Eigen::Vector2d& p) const;
};

// The level, parsed from the compiled-in tables on first use.
const Level& MyWayHome();

// The tables as compiled in (the CSV files' text), for tests and for `rilo env show`.
struct LevelTables {
  std::string_view walls;
  std::string_view portals;
  std::string_view things;
  std::string_view sectors;
  std::string_view textures;
};
const LevelTables& MyWayHomeTables();

// Parses the tables. Throws DataError naming the table, the line and what is wrong (a missing
// column, a number that is not one, a texture without a colour, a wall that is not
// axis-aligned, no vest).
Level ParseLevel(const LevelTables& tables);

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_LEVEL_H_
