#include "env/move_style.h"

#include <algorithm>

#include "common/error.h"

namespace rilo::env {
std::span<const Move> Moves(MoveStyle style) {
  switch (style) {
    case MoveStyle::kFourWay:
      return internal::kFourWayMoves;
    case MoveStyle::kKing:
      return internal::kKingMoves;
    case MoveStyle::kKnight:
      return internal::kKnightMoves;
    case MoveStyle::kSixteenWay:
      return internal::kSixteenWayMoves;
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
