#include "env/doom/level.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string>

#include "common/error.h"

namespace rilo::env::doom {
namespace {

// One CSV table with a header row; fields hold no commas or quotes.
class Table {
 public:
  Table(std::string_view name, std::string_view text) : name_(name) {
    size_t line_number = 0;
    while (!text.empty()) {
      const size_t end = text.find('\n');
      std::string_view line = text.substr(0, end);
      text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.empty()) continue;
      std::vector<std::string_view> fields;
      for (size_t start = 0;;) {
        const size_t comma = line.find(',', start);
        fields.push_back(line.substr(start, comma - start));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      if (header_.empty()) {
        header_ = fields;
        continue;
      }
      if (fields.size() != header_.size()) {
        throw DataError(Where(line_number) + ": " + std::to_string(fields.size()) +
                        " fields; the header has " + std::to_string(header_.size()));
      }
      rows_.push_back(std::move(fields));
      line_numbers_.push_back(line_number);
    }
    if (header_.empty()) throw DataError(std::string(name_) + ": empty table");
  }

  size_t rows() const { return rows_.size(); }

  std::string_view Text(size_t row, std::string_view column) const {
    return rows_[row][Column(column)];
  }

  double Number(size_t row, std::string_view column) const {
    const std::string_view text = Text(row, column);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
      throw DataError(Where(line_numbers_[row]) + ": column '" + std::string(column) + "': '" +
                      std::string(text) + "' is not a number");
    }
    return value;
  }

  int Integer(size_t row, std::string_view column) const {
    const double value = Number(row, column);
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      throw DataError(Where(line_numbers_[row]) + ": column '" + std::string(column) +
                      "': " + std::string(Text(row, column)) + " is not a whole number");
    }
    return static_cast<int>(value);
  }

  std::string Where(size_t line_number) const {
    return std::string(name_) + " line " + std::to_string(line_number);
  }
  std::string WhereRow(size_t row) const { return Where(line_numbers_[row]); }

 private:
  size_t Column(std::string_view column) const {
    for (size_t i = 0; i < header_.size(); ++i) {
      if (header_[i] == column) return i;
    }
    throw DataError(std::string(name_) + ": no column '" + std::string(column) + "'");
  }

  std::string_view name_;
  std::vector<std::string_view> header_;
  std::vector<std::vector<std::string_view>> rows_;
  std::vector<size_t> line_numbers_;
};

Eigen::Vector2d PointOf(const Table& table, size_t row, const char* x, const char* y) {
  return {table.Number(row, x), table.Number(row, y)};
}

// Whether the closed intervals [a0, a1] and [b0, b1] (in any order) share more than a point.
bool Overlaps(double a0, double a1, double b0, double b1) {
  return std::max(std::min(a0, a1), std::min(b0, b1)) <
         std::min(std::max(a0, a1), std::max(b0, b1));
}

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

}  // namespace

Level ParseLevel(const LevelTables& tables) {
  Level level;
  std::map<std::string, Rgb, std::less<>> colours;
  const Table textures("textures.csv", tables.textures);
  for (size_t r = 0; r < textures.rows(); ++r) {
    Rgb colour;
    uint8_t* channels[3] = {&colour.r, &colour.g, &colour.b};
    const char* names[3] = {"r", "g", "b"};
    for (int c = 0; c < 3; ++c) {
      const int value = textures.Integer(r, names[c]);
      if (value < 0 || value > 255) {
        throw DataError(textures.WhereRow(r) + ": column '" + names[c] +
                        "': " + std::to_string(value) + " is outside 0 to 255");
      }
      *channels[c] = static_cast<uint8_t>(value);
    }
    colours[std::string(textures.Text(r, "texture"))] = colour;
  }
  const auto colour_of = [&](const Table& table, size_t row) {
    const auto it = colours.find(table.Text(row, "texture"));
    if (it == colours.end()) {
      throw DataError(table.WhereRow(row) + ": texture '" +
                      std::string(table.Text(row, "texture")) + "' has no colour in textures.csv");
    }
    return it->second;
  };
  const auto flat = colours.find("FLAT1_1");
  if (flat == colours.end()) throw DataError("textures.csv: no FLAT1_1 (the floor and ceiling)");
  level.flat_colour = flat->second;

  const Table walls("walls.csv", tables.walls);
  for (size_t r = 0; r < walls.rows(); ++r) {
    Wall wall{PointOf(walls, r, "x1", "y1"), PointOf(walls, r, "x2", "y2"),
              walls.Integer(r, "sector"), std::string(walls.Text(r, "texture")),
              colour_of(walls, r)};
    if ((wall.a.x() != wall.b.x()) == (wall.a.y() != wall.b.y())) {
      throw DataError(walls.WhereRow(r) +
                      ": the wall is not an axis-aligned segment of positive length");
    }
    level.walls.push_back(std::move(wall));
  }
  if (level.walls.empty()) throw DataError("walls.csv: no walls");

  const Table portals("portals.csv", tables.portals);
  for (size_t r = 0; r < portals.rows(); ++r) {
    level.portals.push_back({PointOf(portals, r, "x1", "y1"), PointOf(portals, r, "x2", "y2"),
                             portals.Integer(r, "front_sector"),
                             portals.Integer(r, "back_sector")});
  }

  const Table sectors("sectors.csv", tables.sectors);
  for (size_t r = 0; r < sectors.rows(); ++r) {
    colour_of(sectors, r);  // the texture must be known
    level.sectors.push_back({sectors.Integer(r, "sector"), PointOf(sectors, r, "x_min", "y_min"),
                             PointOf(sectors, r, "x_max", "y_max"),
                             std::string(sectors.Text(r, "texture"))});
  }

  const Table things("things.csv", tables.things);
  bool have_vest = false;
  for (size_t r = 0; r < things.rows(); ++r) {
    const int type = things.Integer(r, "type");
    if (type == 2018) {
      level.vest = PointOf(things, r, "x", "y");
      have_vest = true;
    } else if (type == 9001) {
      level.spawns.push_back(
          {things.Integer(r, "tid"), PointOf(things, r, "x", "y"), things.Integer(r, "sector")});
    }
  }
  if (!have_vest) throw DataError("things.csv: no vest (type 2018)");
  if (level.spawns.empty()) throw DataError("things.csv: no spawn spots (type 9001)");
  std::sort(level.spawns.begin(), level.spawns.end(),
            [](const Spawn& a, const Spawn& b) { return a.tid < b.tid; });

  level.min = level.max = level.walls.front().a;
  for (const Wall& wall : level.walls) {
    level.min = level.min.cwiseMin(wall.a).cwiseMin(wall.b);
    level.max = level.max.cwiseMax(wall.a).cwiseMax(wall.b);
  }
  return level;
}

const Level& MyWayHome() {
  static const Level level = ParseLevel(MyWayHomeTables());
  return level;
}

bool Level::BoxHitsWall(const Eigen::Vector2d& p) const {
  const double x0 = p.x() - kPlayerRadius;
  const double x1 = p.x() + kPlayerRadius;
  const double y0 = p.y() - kPlayerRadius;
  const double y1 = p.y() + kPlayerRadius;
  for (const Wall& wall : walls) {
    if (wall.a.x() == wall.b.x()) {  // vertical
      if (wall.a.x() > x0 && wall.a.x() < x1 && Overlaps(wall.a.y(), wall.b.y(), y0, y1))
        return true;
    } else if (wall.a.y() > y0 && wall.a.y() < y1 && Overlaps(wall.a.x(), wall.b.x(), x0, x1)) {
      return true;
    }
  }
  return false;
}

bool Level::SegmentHitsWall(const Eigen::Vector2d& p, const Eigen::Vector2d& q) const {
  const Eigen::Vector2d d = q - p;
  for (const Wall& wall : walls) {
    const Eigen::Vector2d e = wall.b - wall.a;
    const double denominator = Cross(d, e);
    const Eigen::Vector2d w = wall.a - p;
    if (denominator == 0.0) {
      // Parallel: they touch only when collinear and overlapping.
      if (Cross(w, d) != 0.0) continue;
      const double dd = d.squaredNorm();
      if (dd == 0.0) continue;
      const double t0 = w.dot(d) / dd;
      const double t1 = (wall.b - p).dot(d) / dd;
      if (std::max(std::min(t0, t1), 0.0) <= std::min(std::max(t0, t1), 1.0)) return true;
      continue;
    }
    const double t = Cross(w, e) / denominator;  // along p -> q
    const double u = Cross(w, d) / denominator;  // along the wall
    if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) return true;
  }
  return false;
}

bool Level::TouchesVest(const Eigen::Vector2d& p) const {
  return std::abs(p.x() - vest.x()) < kVestReach && std::abs(p.y() - vest.y()) < kVestReach;
}

const Spawn& Level::SpawnOf(int tid) const {
  for (const Spawn& spawn : spawns) {
    if (spawn.tid == tid) return spawn;
  }
  throw InputError("no spawn spot with tid " + std::to_string(tid) + "; the level has tids " +
                   std::to_string(spawns.front().tid) + " to " + std::to_string(spawns.back().tid));
}

int Level::SectorAt(const Eigen::Vector2d& p) const {
  for (const Sector& sector : sectors) {
    if (p.x() >= sector.min.x() && p.x() <= sector.max.x() && p.y() >= sector.min.y() &&
        p.y() <= sector.max.y()) {
      return sector.id;
    }
  }
  return -1;
}

}  // namespace rilo::env::doom
