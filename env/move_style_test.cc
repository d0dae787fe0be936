#include "env/move_style.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <utility>

#include "common/error.h"

namespace rilo::env {
namespace {

std::set<std::pair<int, int>> Offsets(MoveStyle style) {
  std::set<std::pair<int, int>> out;
  for (const Move& m : Moves(style)) out.insert({m.drow, m.dcol});
  return out;
}

TEST(MoveStyleTest, CountsAreFourEightEightSixteen) {
  EXPECT_EQ(NumActions(MoveStyle::kFourWay), 4);
  EXPECT_EQ(NumActions(MoveStyle::kKing), 8);
  EXPECT_EQ(NumActions(MoveStyle::kKnight), 8);
  EXPECT_EQ(NumActions(MoveStyle::kSixteenWay), 16);
}

TEST(MoveStyleTest, ExactOffsets) {
  EXPECT_EQ(Offsets(MoveStyle::kFourWay),
            (std::set<std::pair<int, int>>{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}));
  EXPECT_EQ(Offsets(MoveStyle::kKing),
            (std::set<std::pair<int, int>>{
                {-1, -1}, {-1, 0}, {-1, 1}, {0, -1}, {0, 1}, {1, -1}, {1, 0}, {1, 1}}));
  EXPECT_EQ(Offsets(MoveStyle::kKnight),
            (std::set<std::pair<int, int>>{
                {-2, -1}, {-2, 1}, {-1, -2}, {-1, 2}, {1, -2}, {1, 2}, {2, -1}, {2, 1}}));
  // Two along one axis and 0, 1 or 2 along the other.
  std::set<std::pair<int, int>> sixteen;
  for (int a = -2; a <= 2; ++a) {
    for (int b = -2; b <= 2; ++b) {
      if (std::max(std::abs(a), std::abs(b)) == 2) sixteen.insert({a, b});
    }
  }
  EXPECT_EQ(sixteen.size(), 16u);
  EXPECT_EQ(Offsets(MoveStyle::kSixteenWay), sixteen);
}

TEST(MoveStyleTest, NoDuplicatesAndClosedUnderNegation) {
  for (MoveStyle s :
       {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight, MoveStyle::kSixteenWay}) {
    EXPECT_EQ(Offsets(s).size(), Moves(s).size()) << MoveStyleName(s);
    for (const Move& m : Moves(s)) EXPECT_TRUE(HasMove(s, Move{-m.drow, -m.dcol}));
  }
}

TEST(MoveStyleTest, TheRelationsThePaperUses) {
  // 4-way and king never jump; knight and 16-way never move to an adjacent cell.
  for (const Move& m : Moves(MoveStyle::kFourWay)) {
    EXPECT_TRUE(HasMove(MoveStyle::kKing, m));  // 4-way is a subset of king
    EXPECT_FALSE(HasMove(MoveStyle::kKnight, m));
    EXPECT_FALSE(HasMove(MoveStyle::kSixteenWay, m));
  }
  for (const Move& m : Moves(MoveStyle::kKnight)) {
    EXPECT_TRUE(HasMove(MoveStyle::kSixteenWay, m));  // knight is a subset of 16-way
    EXPECT_FALSE(HasMove(MoveStyle::kKing, m));
  }
}

TEST(MoveStyleTest, NamesRoundTripAndBadNamesAreRefusedWithTheAcceptedList) {
  for (const std::string& name : MoveStyleNames()) {
    EXPECT_EQ(MoveStyleName(ParseMoveStyle(name)), name);
  }
  try {
    ParseMoveStyle("bishop");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bishop"), std::string::npos);
    EXPECT_NE(what.find("16-way"), std::string::npos);
  }
}

}  // namespace
}  // namespace rilo::env
