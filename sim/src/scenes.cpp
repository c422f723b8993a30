#include "dpsim/scenes.hpp"

#include <utility>

namespace dpsim {

World BoxRoomWorld(double width_m, double height_m) {
  World world;
  world.name = "box_room";
  world.walls.push_back({{{0.0, 0.0}, {width_m, 0.0}, {width_m, height_m}, {0.0, height_m}}, true});
  return world;
}

World OpenWorld() {
  World world;
  world.name = "open";
  world.walls.push_back({{{1000.0, -1.0}, {1000.0, 1.0}}, false});
  return world;
}

Scenario CommandScenario(World world, Pose2 start, std::vector<Command> commands) {
  Scenario scenario;
  scenario.name = "command_scene";
  scenario.world = std::move(world);
  scenario.start = start;
  scenario.commands = std::move(commands);
  scenario.odometry.ticks_per_rev = 1 << 20;
  scenario.laser.range_sigma_m = 0.0;
  scenario.robot.max_accel_mps2 = 1e6;
  scenario.robot.max_turn_accel_radps2 = 1e6;
  scenario.robot.max_turn_rate_radps = 10.0;
  scenario.robot.max_speed_mps = 5.0;
  return scenario;
}

}  // namespace dpsim
