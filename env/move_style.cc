#include "env/move_style.h"

#include <algorithm>
#include <array>

#include "common/error.h"

namespace rilo::env {
namespace {

// Action order: clockwise from "up" where it applies, so printed policies read naturally.
constexpr std::array<Move, 4> kFourWay{{{-1, 0}, {0, 1}, {1, 0}, {0, -1}}};
constexpr std::array<Move, 8> kKing{
    {{-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}}};
constexpr std::array<Move, 8> kKnight{
    {{-2, 1}, {-1, 2}, {1, 2}, {2, 1}, {2, -1}, {1, -2}, {-1, -2}, {-2, -1}}};
// Two along one axis and 0, 1 or 2 along the other: the 16 cells of the ring at Chebyshev
// distance 2.
constexpr std::array<Move, 16> kSixteenWay{{{-2, 0},
                                            {-2, 1},
                                            {-2, 2},
                                            {-1, 2},
                                            {0, 2},
                                            {1, 2},
                                            {2, 2},
                                            {2, 1},
                                            {2, 0},
                                            {2, -1},
                                            {2, -2},
                                            {1, -2},
                                            {0, -2},
                                            {-1, -2},
                                            {-2, -2},
                                            {-2, -1}}};

}  // namespace

std::span<const Move> Moves(MoveStyle style) {
  switch (style) {
    case MoveStyle::kFourWay:
      return kFourWay;
    case MoveStyle::kKing:
      return kKing;
    case MoveStyle::kKnight:
      return kKnight;
    case MoveStyle::kSixteenWay:
      return kSixteenWay;
  }
  return {};
}

std::string_view MoveStyleName(MoveStyle style) {
  switch (style) {
    case MoveStyle::kFourWay:
      return "4-way";
    case MoveStyle::kKing:
      return "king";
    case MoveStyle::kKnight:
      return "knight";
    case MoveStyle::kSixteenWay:
      return "16-way";
  }
  return "?";
}

const std::vector<std::string>& MoveStyleNames() {
  static const std::vector<std::string> names{"4-way", "king", "knight", "16-way"};
  return names;
}

MoveStyle ParseMoveStyle(std::string_view name) {
  for (MoveStyle style :
       {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight, MoveStyle::kSixteenWay}) {
    if (MoveStyleName(style) == name) return style;
  }
  throw InputError("unknown move style '" + std::string(name) +
                   "'; accepted: 4-way, king, knight, 16-way");
}

bool HasMove(MoveStyle style, Move move) {
  const auto moves = Moves(style);
  return std::find(moves.begin(), moves.end(), move) != moves.end();
}

}  // namespace rilo::env
