#include "env/doom/distance_field.h"

#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "common/check.h"

namespace rilo::env::doom {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Step {
  int dcol;
  int drow;
};
// The king's and the knight's moves.
constexpr Step kSteps[16] = {{1, 0},  {-1, 0},  {0, 1},   {0, -1}, {1, 1},  {1, -1},
                             {-1, 1}, {-1, -1}, {1, 2},   {2, 1},  {-1, 2}, {-2, 1},
                             {1, -2}, {2, -1},  {-1, -2}, {-2, -1}};

}  // namespace

DistanceField::DistanceField(const Level& level, double cell) : origin_(level.min), cell_(cell) {
  RILO_CHECK(cell > 0.0) << "cell " << cell;
  const Eigen::Vector2d extent = level.max - level.min;
  columns_ = static_cast<int>(std::ceil(extent.x() / cell_));
  rows_ = static_cast<int>(std::ceil(extent.y() / cell_));
  const size_t cells = static_cast<size_t>(columns_) * rows_;
  std::vector<char> open(cells);
  std::vector<char> goal(cells);
  for (int row = 0; row < rows_; ++row) {
    for (int col = 0; col < columns_; ++col) {
      const Eigen::Vector2d centre = origin_ + cell_ * Eigen::Vector2d(col + 0.5, row + 0.5);
      const size_t i = static_cast<size_t>(row) * columns_ + col;
      open[i] = !level.BoxHitsWall(centre);
      goal[i] = open[i] && level.TouchesVest(centre);
    }
  }
  // Dijkstra from the vest's cells.
  distance_.assign(cells, kInfinity);
  using Entry = std::pair<double, size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> frontier;
  for (size_t i = 0; i < cells; ++i) {
    if (goal[i]) {
      distance_[i] = 0.0;
      frontier.push({0.0, i});
    }
  }
  const auto is_open = [&](int col, int row) {
    return col >= 0 && col < columns_ && row >= 0 && row < rows_ &&
           open[static_cast<size_t>(row) * columns_ + col];
  };
  while (!frontier.empty()) {
    const auto [d, i] = frontier.top();
    frontier.pop();
    if (d > distance_[i]) continue;
    const int col = static_cast<int>(i % columns_);
    const int row = static_cast<int>(i / columns_);
    for (const Step& s : kSteps) {
      const int c = col + s.dcol;
      const int r = row + s.drow;
      if (!is_open(c, r)) continue;
      // A diagonal or knight move needs the cells it cuts through open too.
      if (s.dcol != 0 && s.drow != 0) {
        const int half_col = std::abs(s.dcol) == 2 ? s.dcol / 2 : 0;
        const int half_row = std::abs(s.drow) == 2 ? s.drow / 2 : 0;
        if (!is_open(col + s.dcol - half_col, row + half_row) ||
            !is_open(col + half_col, row + s.drow - half_row)) {
          continue;
        }
      }
      const double next = d + cell_ * std::hypot(s.dcol, s.drow);
      const size_t j = static_cast<size_t>(r) * columns_ + c;
      if (next < distance_[j]) {
        distance_[j] = next;
        frontier.push({next, j});
      }
    }
  }
  for (double d : distance_) reachable_ += d < kInfinity;
}

double DistanceField::Distance(int col, int row) const {
  if (col < 0 || col >= columns_ || row < 0 || row >= rows_) return kInfinity;
  return distance_[static_cast<size_t>(row) * columns_ + col];
}

double DistanceField::CellAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d g = (p - origin_) / cell_;
  return Distance(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())));
}

double DistanceField::At(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d g = (p - origin_) / cell_ - Eigen::Vector2d(0.5, 0.5);
  const int col = static_cast<int>(std::floor(g.x()));
  const int row = static_cast<int>(std::floor(g.y()));
  const double fx = g.x() - col;
  const double fy = g.y() - row;
  double sum = 0.0;
  double weight = 0.0;
  for (int dr = 0; dr < 2; ++dr) {
    for (int dc = 0; dc < 2; ++dc) {
      const double d = Distance(col + dc, row + dr);
      if (d == kInfinity) continue;
      const double w = (dc ? fx : 1.0 - fx) * (dr ? fy : 1.0 - fy) + 1e-9;
      sum += w * d;
      weight += w;
    }
  }
  return weight > 0.0 ? sum / weight : kInfinity;
}

const DistanceField& MyWayHomeDistances() {
  static const DistanceField field(MyWayHome());
  return field;
}

}  // namespace rilo::env::doom
