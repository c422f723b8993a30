#pragma once
// Scenes built in code, shared by tests, tools and benchmarks (DESIGN.md section 1: scene set-up
// lives once).

#include <vector>

#include "dpsim/scenario.hpp"

namespace dpsim {

// A closed rectangular room with corners (0, 0) and (width_m, height_m).
World BoxRoomWorld(double width_m, double height_m);

// A world with a single short wall far away (x = 1000 m), so that the robot drives in the open.
World OpenWorld();

// A scenario that plays `commands` from `start` in `world`, with ideal odometry (no errors, no
// noise, 2^20 ticks per revolution), a noise-free laser and unlimited acceleration.
Scenario CommandScenario(World world, Pose2 start, std::vector<Command> commands);

}  // namespace dpsim
