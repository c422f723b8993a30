// Loading worlds and scenarios; every invalid fixture gives its message (STYLE.md: one folder of
// invalid inputs per failure mode, each checked for the message it must produce).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dpsim/scenario.hpp"
#include "dpsim/simulation_output.hpp"
#include "dpsim/world.hpp"
#include "dpslam/error.hpp"

namespace dpsim {
namespace {

const std::filesystem::path kSource = DPSLAM_SOURCE_DIR;
const std::filesystem::path kData = DPSLAM_TEST_DATA_DIR;

// The first line of each fixture reads `# expect: TEXT`; loading must fail with TEXT in what().
// An optional second line `# line: N` gives the line the error must name.
std::string ExpectedMessage(const std::filesystem::path& path, int& expected_line) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::string marker = "# expect: ";
  if (line.rfind(marker, 0) != 0) return "";
  const std::string message = line.substr(marker.size());
  std::string second;
  std::getline(in, second);
  expected_line = second.rfind("# line: ", 0) == 0 ? std::stoi(second.substr(8)) : -1;
  return message;
}

std::vector<std::filesystem::path> Fixtures(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

template <typename Load>
void CheckFixtures(const std::filesystem::path& folder, Load load, std::size_t at_least) {
  const auto files = Fixtures(folder);
  EXPECT_GE(files.size(), at_least);
  for (const auto& file : files) {
    int expected_line = -1;
    const std::string expected = ExpectedMessage(file, expected_line);
    ASSERT_FALSE(expected.empty()) << file << " has no '# expect: ' first line";
    try {
      load(file);
      ADD_FAILURE() << file << " loaded without error";
    } catch (const dpslam::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos) << file << "\n  got: " << what
                                                        << "\n  want: " << expected;
      EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
      if (expected_line >= 0) {
        EXPECT_EQ(e.line(), expected_line) << what;
      }
    }
  }
}

TEST(WorldFiles, InvalidWorldsGiveTheirMessages) {
  CheckFixtures(kData / "invalid_worlds", [](const auto& f) { LoadWorld(f); }, 8);
}

TEST(ScenarioFiles, InvalidScenariosGiveTheirMessages) {
  CheckFixtures(kData / "invalid_scenarios", [](const auto& f) { LoadScenario(f); }, 8);
}

TEST(WorldFiles, EveryShippedWorldLoads) {
  std::size_t worlds = 0;
  for (const auto& file : Fixtures(kSource / "worlds")) {
    const World world = LoadWorld(file);
    EXPECT_FALSE(WallSegments(world).empty()) << file;
    ++worlds;
  }
  EXPECT_GE(worlds, 3u);
}

TEST(ScenarioFiles, EveryShippedScenarioLoads) {
  std::size_t scenarios = 0;
  for (const auto& file : Fixtures(kSource / "scenarios")) {
    const Scenario scenario = LoadScenario(file);
    EXPECT_FALSE(scenario.expect.empty()) << file;
    EXPECT_GT(ExpectedDuration(scenario), 0.0) << file;
    ++scenarios;
  }
  EXPECT_GE(scenarios, 4u);
}

// The warehouse's route once closed with a leg straight across the racks, and the robot scraped
// along them for a minute (scenarios/README.md). No shipped route passes through its world but
// stress_clutter's, which was planned without its clutter on purpose.
TEST(ScenarioFiles, ShippedRoutesStayClearOfTheirWorldsButTheClutteredOne) {
  std::size_t routes = 0;
  for (const auto& file : Fixtures(kSource / "scenarios")) {
    const Scenario scenario = LoadScenario(file);
    if (!scenario.route) continue;
    ++routes;
    const std::vector<std::string> obstructions = RouteObstructions(scenario);
    if (file.stem() == "stress_clutter") {
      EXPECT_FALSE(obstructions.empty());
    } else {
      EXPECT_TRUE(obstructions.empty()) << file << ": " << obstructions.front();
    }
  }
  EXPECT_GE(routes, 10u);
}

Scenario RouteThrough(World world, std::vector<dpslam::Point2> waypoints, bool closed) {
  Scenario scenario;
  scenario.world = std::move(world);
  Route route;
  route.waypoints = std::move(waypoints);
  route.closed = closed;
  scenario.route = route;
  return scenario;
}

World WithBox(dpslam::Point2 center, double width, double height, double angle) {
  World world;
  world.boxes.push_back({center, width, height, angle});
  return world;
}

TEST(Routes, ALegThroughAnObstacleNamesTheLegTheObstacleAndWhereItEnters) {
  const std::vector<dpslam::Point2> straight = {{0, 0}, {10, 0}};
  World wall;
  wall.walls.push_back({{{5, -1}, {5, 1}}, false});
  EXPECT_EQ(RouteObstructions(RouteThrough(wall, straight, false)),
            std::vector<std::string>{
                "route leg 1 -> 2, from (0, 0) to (10, 0), enters a wall at (5, 0)"});
  // A box turned a quarter turn: 2 m along y, 1 m along x.
  EXPECT_EQ(RouteObstructions(RouteThrough(WithBox({5, 0}, 2, 1, std::acos(0.0)), straight, false)),
            std::vector<std::string>{
                "route leg 1 -> 2, from (0, 0) to (10, 0), enters a box at (4.5, 0)"});
  World circle;
  circle.circles.push_back({{5, 0.3}, 0.5});  // entered 0.4 m before x = 5
  EXPECT_EQ(RouteObstructions(RouteThrough(circle, straight, false)),
            std::vector<std::string>{
                "route leg 1 -> 2, from (0, 0) to (10, 0), enters a circle at (4.6, 0)"});
  // The first obstacle along the leg is the one named, whatever the order of the world's lists.
  World both = wall;
  both.circles.push_back({{3, 0}, 0.5});
  EXPECT_EQ(RouteObstructions(RouteThrough(both, straight, false)),
            std::vector<std::string>{
                "route leg 1 -> 2, from (0, 0) to (10, 0), enters a circle at (2.5, 0)"});
  // An image pixel at x in [8, 8.5), y in [0, 0.5).
  World image;
  image.image.emplace();
  image.image->resolution_m = 0.5;
  image.image->origin = {0, -5};
  image.image->width = 20;
  image.image->height = 20;
  image.image->occupied.assign(400, 0);
  image.image->occupied[9 * 20 + 16] = 1;
  const std::vector<std::string> pixel = RouteObstructions(RouteThrough(image, straight, false));
  ASSERT_EQ(pixel.size(), 1u);
  EXPECT_NE(pixel[0].find("enters an occupied pixel of the image at (8"), std::string::npos)
      << pixel[0];
}

TEST(Routes, GrazingIsNotReportedAndTheClosingLegOnlyOnAClosedRoute) {
  World beside;
  beside.circles.push_back({{5, 1}, 0.5});  // 0.5 m from the centre line
  EXPECT_TRUE(RouteObstructions(RouteThrough(beside, {{0, 0}, {10, 0}}, false)).empty());
  // The box lies on the diagonal from (10, 10) back to (0, 0) only.
  const World box = WithBox({5, 5}, 1, 1, 0.0);
  const std::vector<dpslam::Point2> corner = {{0, 0}, {10, 0}, {10, 10}};
  EXPECT_TRUE(RouteObstructions(RouteThrough(box, corner, false)).empty());
  EXPECT_EQ(RouteObstructions(RouteThrough(box, corner, true)),
            std::vector<std::string>{"route leg 3 -> 1 (the lap's closing leg), from (10, 10) to "
                                     "(0, 0), enters a box at (5.5, 5.5)"});
  // A start away from the first waypoint adds the leg to it.
  Scenario away = RouteThrough(WithBox({-2, 0}, 1, 1, 0.0), {{0, 0}, {10, 0}}, false);
  away.start = dpslam::Pose2{-4, 0, 0};
  EXPECT_EQ(RouteObstructions(away),
            std::vector<std::string>{"route leg from the start to waypoint 1, from (-4, 0) to "
                                     "(0, 0), enters a box at (-2.5, 0)"});
}

// Every leg against every obstacle is bounded work: past the bound the check says it was not
// made (a hostile file must not make `dpslam simulate` take long before it starts).
TEST(Routes, TooManyLegsTimesObstaclesAreNotCheckedAndSaySo) {
  World zigzag;
  WallChain chain;
  for (int i = 0; i <= 6000; ++i) chain.points.push_back({0.01 * i, 50.0 + (i % 2)});
  zigzag.walls.push_back(chain);
  std::vector<dpslam::Point2> waypoints;
  for (int i = 0; i < 10000; ++i) waypoints.push_back({0.001 * i, i % 2 == 0 ? 0.0 : 1.0});
  const std::vector<std::string> result =
      RouteObstructions(RouteThrough(zigzag, waypoints, false));
  EXPECT_EQ(result, std::vector<std::string>{"the route's 9999 legs were not checked against the "
                                             "world (too many legs and obstacles)"});
}

TEST(WorldFiles, LoopCorridorShape) {
  const World world = LoadWorld(kSource / "worlds/loop_corridor.yaml");
  const Bounds b = WorldBounds(world);
  EXPECT_NEAR(b.max_x - b.min_x, 17.2, 0.5);
  EXPECT_NEAR(b.max_y - b.min_y, 15.5, 0.5);
  ASSERT_EQ(world.doors.size(), 2u);
  EXPECT_TRUE(world.doors[0].open);
  EXPECT_FALSE(world.doors[1].open);
}

TEST(ScenarioFiles, ResolvedScenarioLoadsBackTheSame) {
  const Scenario original = LoadScenario(kSource / "scenarios/loop_1lap.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "dpsim_resolved_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "scenario.yaml");
    out << ScenarioToYaml(original, 77);
  }
  const Scenario again = LoadScenario(dir / "scenario.yaml");
  EXPECT_EQ(again.seed, 77u);
  EXPECT_EQ(again.world_path, std::filesystem::absolute(original.world_path));
  EXPECT_EQ(again.odometry.left_radius_error, original.odometry.left_radius_error);
  EXPECT_EQ(again.laser.range_sigma_m, original.laser.range_sigma_m);
  ASSERT_TRUE(again.route.has_value());
  EXPECT_EQ(again.route->waypoints.size(), original.route->waypoints.size());
  EXPECT_EQ(again.expect, original.expect);
  EXPECT_EQ(again.slam_config_yaml, original.slam_config_yaml);
  EXPECT_EQ(StartPose(again).theta, StartPose(original).theta);
  std::filesystem::remove_all(dir);
}

TEST(Raster, BoxRoomIsClosedAndFilled) {
  World world;
  world.walls.push_back({{{0, 0}, {4, 0}, {4, 3}, {0, 3}}, true});
  world.boxes.push_back({{2.0, 1.5}, 0.5, 0.5, 0.0});
  const auto image = RasteriseWorld(world, 0.05, {1.0, 1.0});
  EXPECT_EQ(image.width, 120);  // 4 m + 2 x 1 m margin
  EXPECT_EQ(image.height, 100);
  auto at = [&](double x, double y) {
    const int col = static_cast<int>((x - image.origin_x_m) / image.resolution_m);
    const int row = image.height - 1 - static_cast<int>((y - image.origin_y_m) / image.resolution_m);
    return image.at(col, row);
  };
  EXPECT_EQ(at(1.0, 1.0), 254);  // free inside
  EXPECT_EQ(at(2.0, 1.5), 0);    // the box
  EXPECT_EQ(at(-0.5, 1.0), 205); // outside
  EXPECT_EQ(std::min(at(-0.02, 1.0), at(0.02, 1.0)), 0);  // the walls
  EXPECT_EQ(std::min(at(3.98, 2.0), at(4.02, 2.0)), 0);
}

}  // namespace
}  // namespace dpsim
