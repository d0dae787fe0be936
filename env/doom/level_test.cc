#include "env/doom/level.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace rilo::env::doom {
namespace {

TEST(LevelTest, HoldsTheScenariosFacts) {
  const Level& level = MyWayHome();
  EXPECT_EQ(level.walls.size(), 76u);
  EXPECT_EQ(level.portals.size(), 18u);
  EXPECT_EQ(level.sectors.size(), 18u);
  ASSERT_EQ(level.spawns.size(), 17u);
  for (int i = 0; i < 17; ++i) EXPECT_EQ(level.spawns[static_cast<size_t>(i)].tid, 10 + i);
  EXPECT_EQ(level.vest, Eigen::Vector2d(1040, -352));  // the vest, not tid 22's spawn spot
  EXPECT_EQ(level.SectorAt(level.vest), 8);
  EXPECT_EQ(level.SpawnOf(10).position, Eigen::Vector2d(240, -176));
  EXPECT_EQ(level.SpawnOf(15).sector, 16);
  EXPECT_EQ(level.min, Eigen::Vector2d(160, -704));
  EXPECT_EQ(level.max, Eigen::Vector2d(1120, 128));
  EXPECT_EQ(level.flat_colour.r, 64);
  EXPECT_THROW(level.SpawnOf(9), InputError);
}

TEST(LevelTest, EverySpawnSpotFitsThePlayerInItsSector) {
  const Level& level = MyWayHome();
  for (const Spawn& spawn : level.spawns) {
    EXPECT_FALSE(level.BoxHitsWall(spawn.position)) << "tid " << spawn.tid;
    const Sector& box = level.sectors[static_cast<size_t>(spawn.sector)];
    EXPECT_TRUE(spawn.position.x() >= box.min.x() && spawn.position.x() <= box.max.x() &&
                spawn.position.y() >= box.min.y() && spawn.position.y() <= box.max.y())
        << "tid " << spawn.tid;
  }
}

// A wall's front, one unit to the right of its middle, lies in its own sector's box: the
// renderer's back-face test relies on the orientation.
TEST(LevelTest, WallsFaceIntoTheirSectors) {
  const Level& level = MyWayHome();
  for (const Wall& wall : level.walls) {
    const Eigen::Vector2d along = (wall.b - wall.a).normalized();
    const Eigen::Vector2d front = (wall.a + wall.b) / 2 + Eigen::Vector2d(along.y(), -along.x());
    const Sector& box = level.sectors[static_cast<size_t>(wall.sector)];
    EXPECT_TRUE(front.x() > box.min.x() && front.x() < box.max.x() && front.y() > box.min.y() &&
                front.y() < box.max.y())
        << "wall " << wall.a.transpose() << " -> " << wall.b.transpose();
  }
}

TEST(LevelTest, TheBoxTouchesButDoesNotOverlapAtItsRadius) {
  const Level& level = MyWayHome();              // room 0: x 160..320, y -256..-96
  EXPECT_FALSE(level.BoxHitsWall({176, -176}));  // 16 from the west wall: touching
  EXPECT_TRUE(level.BoxHitsWall({175.9, -176}));
  EXPECT_FALSE(level.BoxHitsWall({240, -112}));
  EXPECT_TRUE(level.BoxHitsWall({240, -111.9}));
  // The doorway east (x = 320, y -208..-144) lets the box through; its jambs do not.
  EXPECT_FALSE(level.BoxHitsWall({320, -176}));
  EXPECT_TRUE(level.BoxHitsWall({320, -195}));
  EXPECT_TRUE(level.SegmentHitsWall({240, -176}, {100, -176}));
  EXPECT_FALSE(level.SegmentHitsWall({240, -176}, {400, -176}));  // through the doorway
  EXPECT_TRUE(level.TouchesVest({1040 + 35.9, -352}));
  EXPECT_FALSE(level.TouchesVest({1040 + 36, -352}));
}

LevelTables Tables() { return MyWayHomeTables(); }

void ExpectDataError(const LevelTables& tables, const std::string& needle) {
  try {
    ParseLevel(tables);
    ADD_FAILURE() << "parsed; expected an error with '" << needle << "'";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(LevelTest, DamagedTablesAreNamed) {
  LevelTables tables = Tables();
  tables.walls =
      "line,sector,x1,y1,x2,y2,length,texture,offsetx\n0,0,160,-256,1x60,-96,160,BIGDOOR2,0\n";
  ExpectDataError(tables, "walls.csv line 2: column 'x2': '1x60' is not a number");
  tables.walls =
      "line,sector,x1,y1,x2,y2,length,texture,offsetx\n0,0,160,-256,170,-96,160,BIGDOOR2,0\n";
  ExpectDataError(tables, "walls.csv line 2: the wall is not an axis-aligned segment");
  tables.walls =
      "line,sector,x1,y1,x2,y2,length,texture,offsetx\n0,0,160,-256,160,-96,160,NOPE,0\n";
  ExpectDataError(tables, "texture 'NOPE' has no colour in textures.csv");
  tables.walls = "line,sector,x1,y1\n0,0,160\n";
  ExpectDataError(tables, "walls.csv line 2: 3 fields; the header has 4");
  tables = Tables();
  tables.things = "thing,tid,type,x,y,angle,sector\n2,10,9001,240.0,-176.0,0,0\n";
  ExpectDataError(tables, "no vest (type 2018)");
  tables = Tables();
  tables.textures = "texture,r,g,b\nFLAT1_1,64,46,300\n";
  ExpectDataError(tables, "column 'b': 300 is outside 0 to 255");
  tables = Tables();
  tables.portals = "";
  ExpectDataError(tables, "portals.csv: empty table");
}

}  // namespace
}  // namespace rilo::env::doom
