// A planner-driven doom-myway agent: it turns toward the direction in which the geodesic
// distance to the vest (distance_field.h) falls fastest and walks when facing it, within the
// buttons its action space has (with `right`, every turn is a right turn). It is the reference
// that tests hold the physics and the level against (the facts' shortest paths), and what
// `rilo env show --episode-png` draws until a trained policy can be.
// Thread safety: stateless; Act reads the world only.
#ifndef RILO_ENV_DOOM_GEODESIC_AGENT_H_
#define RILO_ENV_DOOM_GEODESIC_AGENT_H_

#include "env/doom/doom_world.h"

namespace rilo::env::doom {

// The action (an index into ActionButtons(world.config().actions)) the agent takes now.
int GeodesicAction(const DoomWorld& world);

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_GEODESIC_AGENT_H_
