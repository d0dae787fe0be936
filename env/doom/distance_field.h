// Geodesic distance to the vest from every place the player can stand, for the expert's
// dense reward and for planner-driven agents in tests. Computed once per level over a grid of
// square cells by Dijkstra with 16 neighbour moves (the 8 of a king and the 8 of a knight), so
// a straight line in any direction is overestimated by at most 2.7% (half-way between an axis
// and a knight move); a cell is open when the player's box at its centre
// overlaps no wall, and distance 0 where the player there touches the vest.
// Thread safety: immutable after construction.
#ifndef RILO_ENV_DOOM_DISTANCE_FIELD_H_
#define RILO_ENV_DOOM_DISTANCE_FIELD_H_

#include <Eigen/Core>
#include <vector>

#include "env/doom/level.h"

namespace rilo::env::doom {

class DistanceField {
 public:
  // `cell`: the grid's cell side in map units (> 0).
  explicit DistanceField(const Level& level, double cell = 4.0);

  // The distance at `p`, interpolated bilinearly between the reachable cell centres around
  // it; infinity where none of them is reachable (outside the level, inside a wall).
  double At(const Eigen::Vector2d& p) const;
  // The distance of the cell holding `p` (no interpolation); infinity outside the grid.
  double CellAt(const Eigen::Vector2d& p) const;

  double cell() const { return cell_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  // Cells from which the vest can be reached.
  int reachable_cells() const { return reachable_; }

 private:
  double Distance(int col, int row) const;

  Eigen::Vector2d origin_;  // the corner of cell (0, 0)
  double cell_;
  int columns_ = 0;
  int rows_ = 0;
  int reachable_ = 0;
  std::vector<double> distance_;  // row-major; infinity where unreachable
};

// The field of MyWayHome() at the default cell size, built on first use.
const DistanceField& MyWayHomeDistances();

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_DISTANCE_FIELD_H_
