// The four move styles of the paper (Fig. 1 c-f): each action of an agent is one move, an
// offset (drow, dcol) from its cell. Knight and 16-way moves jump: only the landing cell
// counts. Every move set holds the negation of each of its moves, so distances to the goal
// can be found by searching from the goal. Thread-safe: constant tables.
#ifndef RILO_ENV_MOVE_STYLE_H_
#define RILO_ENV_MOVE_STYLE_H_

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rilo::env {

enum class MoveStyle { kFourWay, kKing, kKnight, kSixteenWay };

struct Move {
  int drow;
  int dcol;
  friend bool operator==(const Move&, const Move&) = default;
};

namespace internal {
// Action order: clockwise from "up" where it applies, so printed policies read naturally.
// Exposed for code that wants the move lists as compile-time constants (the planner's
// search); everyone else uses Moves().
inline constexpr std::array<Move, 4> kFourWayMoves{{{-1, 0}, {0, 1}, {1, 0}, {0, -1}}};
inline constexpr std::array<Move, 8> kKingMoves{
    {{-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}}};
inline constexpr std::array<Move, 8> kKnightMoves{
    {{-2, 1}, {-1, 2}, {1, 2}, {2, 1}, {2, -1}, {1, -2}, {-1, -2}, {-2, -1}}};
// Two along one axis and 0, 1 or 2 along the other: the 16 cells of the ring at Chebyshev
// distance 2.
inline constexpr std::array<Move, 16> kSixteenWayMoves{{{-2, 0},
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
}  // namespace internal

// The moves of a style, in action order: action a is Moves(style)[a].
std::span<const Move> Moves(MoveStyle style);
inline int NumActions(MoveStyle style) { return static_cast<int>(Moves(style).size()); }

// "4-way", "king", "knight", "16-way".
std::string_view MoveStyleName(MoveStyle style);
// Parses a name above; throws InputError naming the bad value and the accepted ones.
MoveStyle ParseMoveStyle(std::string_view name);
const std::vector<std::string>& MoveStyleNames();

// True when `move` is one of style's moves (for "moves outside the expert's set").
bool HasMove(MoveStyle style, Move move);

}  // namespace rilo::env

#endif  // RILO_ENV_MOVE_STYLE_H_
