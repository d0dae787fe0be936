#include "env/doom/geodesic_agent.h"

#include <cmath>
#include <numbers>

#include "common/check.h"

namespace rilo::env::doom {
namespace {

constexpr double kLookAhead = 24.0;   // map units: the probe circle's radius
constexpr double kWalkWithin = 10.0;  // degrees off the best heading at which it walks

int ActionWith(ActionSpace space, const Buttons& wanted) {
  const auto actions = ActionButtons(space);
  for (size_t a = 0; a < actions.size(); ++a) {
    if (actions[a] == wanted) return static_cast<int>(a);
  }
  RILO_CHECK(false) << "action space " << ActionSpaceName(space) << " lacks "
                    << ButtonsName(wanted);
  return 0;
}

}  // namespace

int GeodesicAction(const DoomWorld& world) {
  const DistanceField& field = world.distances();
  const Eigen::Vector2d p = world.player().position;
  double best = field.At(p);
  double heading = world.player().angle;
  for (int a = 0; a < 360; a += 5) {
    const double radians = a * std::numbers::pi / 180.0;
    const double d =
        field.At(p + kLookAhead * Eigen::Vector2d(std::cos(radians), std::sin(radians)));
    if (d < best) {
      best = d;
      heading = a;
    }
  }
  const double error = std::remainder(heading - world.player().angle, 360.0);  // > 0: left
  const ActionSpace space = world.config().actions;
  const bool walk = std::abs(error) <= kWalkWithin;
  if (walk) return ActionWith(space, {true, false, false});
  const bool left = error > 0 && space != ActionSpace::kRight;
  // multi and right may walk while turning once nearly facing the way; single may not.
  const bool turn_walk =
      space != ActionSpace::kSingle && std::abs(error) <= 3 * kWalkWithin && (left || error < 0);
  return ActionWith(space, {turn_walk, left, !left});
}

}  // namespace rilo::env::doom
