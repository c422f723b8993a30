#include "dpsim/simulator.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "dpsim/random.hpp"
#include "dpslam/error.hpp"
#include "format.hpp"

namespace dpsim {
namespace {

using internal::FormatNumber;

using dpslam::Pose2;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kBumpDurationS = 0.1;
constexpr double kTimeEpsilonS = 1e-9;
constexpr const char* kHostname = "dpsim";
constexpr std::uint16_t kPersonCategory = 0x0002;
// A contact episode ends after this long without touching (grazing contacts flicker).
constexpr double kContactGapS = 0.2;
// Route::stuck_timeout_s: the robot counts as making progress once it moved or turned this much.
constexpr double kStuckDistanceM = 0.05;
constexpr double kStuckTurnRad = 0.2;

std::string FormatFixed(double value, int digits) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, digits);
  return std::string(buffer, result.ptr);
}

b2Vec2 ToB2(Point2 p) { return {static_cast<float>(p.x), static_cast<float>(p.y)}; }

// Closest hit along a ray, ignoring one fixture (the robot's own body).
class ClosestHit : public b2RayCastCallback {
 public:
  explicit ClosestHit(const b2Fixture* ignore) : ignore_(ignore) {}
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float fraction) override {
    if (fixture == ignore_) return -1.0f;
    fraction_ = std::min(fraction_, fraction);
    return fraction;
  }
  float fraction() const { return fraction_; }
  void Reset() { fraction_ = 1.0f; }

 private:
  const b2Fixture* ignore_;
  float fraction_ = 1.0f;
};

struct Person {
  PersonSpec spec;
  b2Body* body = nullptr;
  std::size_t target = 1;
  int direction = 1;  // +1 forward along the path, -1 back (back-and-forth paths)
  bool active = false;
};

// One episode of the robot touching the world (walls, boxes, circles; people never touch it).
struct ContactEpisode {
  bool open = false;
  double start_s = 0.0;
  double last_touch_s = 0.0;     // end of the last physics step in which the robot touched
  Point2 where;                  // first contact point (world metres)
  Pose2 truth_start;             // true pose at the start
  double truth_path_m = 0.0;     // true path length during the episode
  double odometry_path_m = 0.0;  // odometry path length during the episode
};

struct WheelState {
  double slip_magnitude = 0.0;   // share of traction lost while slipping
  double slip_until_s = -1.0;
  double measured_angle_rad = 0.0;  // encoder's view of the wheel angle (noisy)
  std::int64_t spike_ticks = 0;     // encoder offset from spikes
  std::int64_t last_ticks = 0;
};

}  // namespace

struct Simulator::Impl {
  Scenario scenario;
  std::uint64_t seed;
  double dt;
  std::unique_ptr<b2World> world;
  b2Body* robot = nullptr;
  b2Fixture* robot_fixture = nullptr;
  std::vector<Person> people;

  Rng encoder_left, encoder_right, laser_noise, laser_spurious, laser_dropout;
  Rng slip_rng, bump_rng, spike_rng, corrupt_rng;

  std::int64_t step_index = 0;
  bool finished = false;
  std::size_t odometry_count = 0;
  std::size_t scan_count = 0;

  // Controller state.
  double v_mps = 0.0;
  double w_radps = 0.0;
  std::vector<Point2> targets;
  std::size_t target_index = 0;
  double end_time_s = 0.0;  // commands' end, or duration

  // Wheels, odometry, events.
  WheelState left, right;
  Pose2 odom_pose;
  Pose2 last_odom_record_pose;
  double last_odom_record_time_s = 0.0;
  double last_odom_tv_mps = 0.0;
  double distance_m = 0.0;
  std::vector<EventSpec> pending_events;  // sorted by time
  std::size_t next_event = 0;
  double bump_until_s = -1.0;
  b2Vec2 bump_velocity{0.0f, 0.0f};
  double bump_turn_radps = 0.0;
  double corrupt_share = -1.0;  // >= 0: the next scan is corrupted
  ContactEpisode contact;
  // Route::stuck_timeout_s: where and when the robot last made progress.
  Pose2 progress_pose;
  double progress_time_s = 0.0;

  Impl(const Scenario& s, std::uint64_t seed_in)
      : scenario(s),
        seed(seed_in),
        dt(s.physics_step_s),
        encoder_left(seed_in, RandomStream::kEncoderLeft),
        encoder_right(seed_in, RandomStream::kEncoderRight),
        laser_noise(seed_in, RandomStream::kLaserNoise),
        laser_spurious(seed_in, RandomStream::kLaserSpurious),
        laser_dropout(seed_in, RandomStream::kLaserDropout),
        slip_rng(seed_in, RandomStream::kWheelSlip),
        bump_rng(seed_in, RandomStream::kBump),
        spike_rng(seed_in, RandomStream::kEncoderSpike),
        corrupt_rng(seed_in, RandomStream::kCorruptedScan) {
    ValidateScenario(scenario);
    world = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
    BuildStatic();
    BuildRobot();
    BuildPeople();
    BuildRoute();
    pending_events = scenario.events;
    std::stable_sort(pending_events.begin(), pending_events.end(),
                     [](const EventSpec& a, const EventSpec& b) { return a.time_s < b.time_s; });
    odom_pose = StartPose(scenario);
    last_odom_record_pose = odom_pose;
    progress_pose = odom_pose;
  }

  double time_s() const { return static_cast<double>(step_index) * dt; }

  void BuildStatic() {
    b2BodyDef def;
    def.type = b2_staticBody;
    b2Body* body = world->CreateBody(&def);
    // Two-sided edges: Box2D 2.4 chain shapes (and one-sided edges) collide from one side only.
    for (const Segment& seg : WallSegments(scenario.world)) {
      if (std::hypot(seg.b.x - seg.a.x, seg.b.y - seg.a.y) < 1e-4) continue;
      b2EdgeShape edge;
      edge.SetTwoSided(ToB2(seg.a), ToB2(seg.b));
      b2FixtureDef fixture;
      fixture.shape = &edge;
      fixture.friction = 0.0f;
      body->CreateFixture(&fixture);
    }
    for (const BoxObstacle& box : scenario.world.boxes) {
      b2PolygonShape shape;
      shape.SetAsBox(static_cast<float>(box.width_m / 2), static_cast<float>(box.height_m / 2),
                     ToB2(box.center), static_cast<float>(box.angle_rad));
      b2FixtureDef fixture;
      fixture.shape = &shape;
      fixture.friction = 0.0f;
      body->CreateFixture(&fixture);
    }
    for (const CircleObstacle& circle : scenario.world.circles) {
      b2CircleShape shape;
      shape.m_p = ToB2(circle.center);
      shape.m_radius = static_cast<float>(circle.radius_m);
      b2FixtureDef fixture;
      fixture.shape = &shape;
      fixture.friction = 0.0f;
      body->CreateFixture(&fixture);
    }
  }

  void BuildRobot() {
    const Pose2 start = StartPose(scenario);
    b2BodyDef def;
    def.type = b2_dynamicBody;  // a kinematic body would pass through static walls
    def.position = ToB2({start.x, start.y});
    def.angle = static_cast<float>(start.theta);
    def.allowSleep = false;
    def.bullet = true;
    robot = world->CreateBody(&def);
    b2CircleShape shape;
    shape.m_radius = static_cast<float>(scenario.robot.radius_m);
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.density = 20.0f;
    fixture.friction = 0.0f;
    robot_fixture = robot->CreateFixture(&fixture);
  }

  void BuildPeople() {
    for (const PersonSpec& spec : scenario.people) {
      Person person;
      person.spec = spec;
      b2BodyDef def;
      def.type = b2_kinematicBody;  // walks its path through anything
      def.position = ToB2(spec.path[0]);
      def.allowSleep = false;
      def.enabled = spec.start_time_s <= 0.0;
      person.active = def.enabled;
      person.body = world->CreateBody(&def);
      b2CircleShape shape;
      shape.m_radius = static_cast<float>(spec.radius_m);
      b2FixtureDef fixture;
      fixture.shape = &shape;
      // People never touch the robot: a kinematic body would squeeze the robot through a static
      // wall. Ray casts ignore collision filters, so the laser still sees them.
      fixture.filter.categoryBits = kPersonCategory;
      fixture.filter.maskBits = 0;
      person.body->CreateFixture(&fixture);
      people.push_back(person);
    }
  }

  void BuildRoute() {
    if (scenario.route) {
      const Route& route = *scenario.route;
      const Pose2 start = StartPose(scenario);
      const Point2 first = route.waypoints[0];
      if (std::hypot(first.x - start.x, first.y - start.y) > route.tolerance_m) {
        targets.push_back(first);
      }
      const int laps = route.closed ? route.laps : 1;
      for (int lap = 0; lap < laps; ++lap) {
        for (std::size_t i = 1; i < route.waypoints.size(); ++i) targets.push_back(route.waypoints[i]);
        if (route.closed) targets.push_back(first);
      }
    }
    end_time_s = TimeLimit(scenario);
  }

  Pose2 TruePose() const {
    const b2Vec2 p = robot->GetPosition();
    return {p.x, p.y, dpslam::WrapAngle(robot->GetAngle())};
  }

  // The (v, w) the controller asks for at the current time.
  void DesiredCommand(double& v_des, double& w_des) {
    v_des = 0.0;
    w_des = 0.0;
    const double t = time_s();
    if (!scenario.commands.empty()) {
      double begin = 0.0;
      for (const Command& c : scenario.commands) {
        if (t < begin + c.duration_s - kTimeEpsilonS) {
          v_des = c.v_mps;
          w_des = c.w_radps;
          return;
        }
        begin += c.duration_s;
      }
      return;
    }
    if (!scenario.route) return;
    const Route& route = *scenario.route;
    const Pose2 pose = TruePose();
    while (target_index < targets.size()) {
      const Point2 target = targets[target_index];
      if (std::hypot(target.x - pose.x, target.y - pose.y) > route.tolerance_m) break;
      ++target_index;
    }
    GiveUpWhenStuck(pose, route);
    if (target_index >= targets.size()) return;
    // Heading control on the true pose: the route is followed by an ideal navigator, so that a
    // drifting odometry does not steer the robot into walls.
    const Point2 target = targets[target_index];
    const double error = dpslam::AngleDifference(std::atan2(target.y - pose.y, target.x - pose.x),
                                                 pose.theta);
    const double max_w = scenario.robot.max_turn_rate_radps;
    w_des = std::clamp(2.5 * error, -max_w, max_w);
    v_des = route.speed_mps * std::clamp(1.0 - std::abs(error) / (std::numbers::pi / 4.0), 0.0, 1.0);
  }

  // Route::stuck_timeout_s: skips the current waypoint when the robot made no progress for that
  // long.
  void GiveUpWhenStuck(const Pose2& pose, const Route& route) {
    const double t = time_s();
    if (std::hypot(pose.x - progress_pose.x, pose.y - progress_pose.y) >= kStuckDistanceM ||
        std::abs(dpslam::AngleDifference(pose.theta, progress_pose.theta)) >= kStuckTurnRad) {
      progress_pose = pose;
      progress_time_s = t;
      return;
    }
    if (route.stuck_timeout_s <= 0.0 || t - progress_time_s < route.stuck_timeout_s) return;
    if (target_index < targets.size()) ++target_index;
    progress_pose = pose;
    progress_time_s = t;
  }

  // The first touching contact point of the robot, if it touches anything now.
  bool TouchPoint(Point2& where) const {
    for (const b2ContactEdge* edge = robot->GetContactList(); edge != nullptr; edge = edge->next) {
      b2Contact* touch = edge->contact;
      if (!touch->IsTouching() || !touch->IsEnabled()) continue;
      b2WorldManifold manifold;
      touch->GetWorldManifold(&manifold);
      where = {manifold.points[0].x, manifold.points[0].y};
      return true;
    }
    return false;
  }

  // Logs every contact of the robot with the world as one event per episode (DESIGN.md
  // section 4): kind "contact" at the episode's start, magnitude its duration in seconds.
  // Called after every physics step with the step's true and odometry travel.
  void TrackContact(double truth_step_m, double odometry_step_m, const SimulationSink& sink) {
    const double t = time_s();
    Point2 where;
    const bool touching = TouchPoint(where);
    if (contact.open) {
      contact.truth_path_m += truth_step_m;
      contact.odometry_path_m += odometry_step_m;
    }
    if (touching) {
      if (!contact.open) {
        contact = ContactEpisode{};
        contact.open = true;
        contact.start_s = t - dt;
        contact.where = where;
        contact.truth_start = TruePose();
        contact.truth_path_m = truth_step_m;
        contact.odometry_path_m = odometry_step_m;
      }
      contact.last_touch_s = t;
    } else if (contact.open && t - contact.last_touch_s >= kContactGapS - kTimeEpsilonS) {
      CloseContact(sink);
    }
  }

  void CloseContact(const SimulationSink& sink) {
    if (!contact.open) return;
    contact.open = false;
    SimEvent event;
    event.kind = "contact";
    // Whole physics steps and millimetres: the sums of steps carry float noise.
    event.time_s = std::round(contact.start_s / dt) * dt;
    event.magnitude = std::round((contact.last_touch_s - contact.start_s) / dt) * dt;
    const Pose2 now = TruePose();
    auto mm = [](double metres) { return FormatFixed(metres, 3); };
    event.detail = "duration_s=" + FormatFixed(event.magnitude, 3) + " x=" + mm(contact.where.x) +
                   " y=" + mm(contact.where.y) + " truth_path_m=" + mm(contact.truth_path_m) +
                   " odometry_path_m=" + mm(contact.odometry_path_m) + " truth_shift_m=" +
                   mm(std::hypot(now.x - contact.truth_start.x, now.y - contact.truth_start.y));
    Emit(event, sink);
  }

  bool IsOver() const {
    if (end_time_s > 0.0 && time_s() >= end_time_s - kTimeEpsilonS) return true;
    if (scenario.route && target_index >= targets.size()) return true;
    return false;
  }

  void Emit(const SimEvent& event, const SimulationSink& sink) {
    if (sink.on_event) sink.on_event(event);
  }

  void Apply(const EventSpec& e, bool random, const SimulationSink& sink) {
    SimEvent event;
    event.time_s = time_s();
    event.kind = EventKindName(e.kind);
    event.magnitude = e.magnitude;
    event.random = random;
    const char* wheel_name = e.wheel == Wheel::kLeft ? "left" : "right";
    WheelState& wheel = e.wheel == Wheel::kLeft ? left : right;
    switch (e.kind) {
      case EventKind::kWheelSlip:
        wheel.slip_magnitude = e.magnitude;
        wheel.slip_until_s = event.time_s + e.duration_s;
        event.detail = std::string("wheel=") + wheel_name + " duration_s=" + FormatNumber(e.duration_s);
        break;
      case EventKind::kBump: {
        const double heading = TruePose().theta + e.direction_deg * kDegToRad;
        const double speed = e.magnitude / kBumpDurationS;
        bump_velocity = {static_cast<float>(speed * std::cos(heading)),
                         static_cast<float>(speed * std::sin(heading))};
        bump_turn_radps = e.turn_deg * kDegToRad / kBumpDurationS;
        bump_until_s = event.time_s + kBumpDurationS;
        event.detail = "direction_deg=" + FormatNumber(e.direction_deg) +
                       " turn_deg=" + FormatNumber(e.turn_deg);
        break;
      }
      case EventKind::kEncoderSpike:
        wheel.spike_ticks += static_cast<std::int64_t>(std::llround(e.magnitude));
        event.detail = std::string("wheel=") + wheel_name;
        break;
      case EventKind::kCorruptedScan:
        corrupt_share = e.magnitude;
        event.detail = "scan=next";
        break;
    }
    Emit(event, sink);
  }

  void RandomEvents(double travelled_m, const SimulationSink& sink) {
    const EventRates& rates = scenario.event_rates;
    auto draw = [&](Rng& rng, double per_m, EventKind kind) {
      if (per_m <= 0.0) return;
      if (!rng.Bernoulli(per_m * travelled_m)) return;
      EventSpec e;
      e.kind = kind;
      e.time_s = time_s();
      const double scale = rng.Uniform(0.5, 1.5);
      e.wheel = rng.Bernoulli(0.5) ? Wheel::kLeft : Wheel::kRight;
      switch (kind) {
        case EventKind::kWheelSlip: e.magnitude = std::min(1.0, 0.5 * scale); break;
        case EventKind::kBump:
          e.magnitude = 0.1 * scale;
          e.direction_deg = rng.Uniform(0.0, 360.0);
          e.turn_deg = rng.Uniform(-5.0, 5.0);
          break;
        case EventKind::kEncoderSpike:
          e.magnitude = std::round(200.0 * scale) * (rng.Bernoulli(0.5) ? 1.0 : -1.0);
          break;
        case EventKind::kCorruptedScan: e.magnitude = std::min(1.0, 0.5 * scale); break;
      }
      Apply(e, true, sink);
    };
    draw(slip_rng, rates.wheel_slip_per_m, EventKind::kWheelSlip);
    draw(bump_rng, rates.bump_per_m, EventKind::kBump);
    draw(spike_rng, rates.encoder_spike_per_m, EventKind::kEncoderSpike);
    draw(corrupt_rng, rates.corrupted_scan_per_m, EventKind::kCorruptedScan);
  }

  void PersonEvent(std::size_t index, const SimulationSink& sink) {
    SimEvent event;
    event.time_s = time_s();
    event.kind = "person";
    event.magnitude = people[index].spec.speed_mps;
    const Point2 from = people[index].spec.path.front();
    event.detail = "id=" + std::to_string(index) + " radius_m=" + FormatNumber(people[index].spec.radius_m) +
                   " from=" + FormatNumber(from.x) + ";" + FormatNumber(from.y);
    Emit(event, sink);
  }

  void MovePeople(const SimulationSink& sink) {
    const double t = time_s();
    if (step_index == 0) {
      for (std::size_t i = 0; i < people.size(); ++i) {
        if (people[i].active) PersonEvent(i, sink);
      }
    }
    for (std::size_t i = 0; i < people.size(); ++i) {
      Person& person = people[i];
      if (!person.active) {
        if (t + kTimeEpsilonS < person.spec.start_time_s) continue;
        person.active = true;
        person.body->SetEnabled(true);
        PersonEvent(i, sink);
      }
      const b2Vec2 p = person.body->GetPosition();
      const auto& path = person.spec.path;
      double step = person.spec.speed_mps * dt;
      Point2 target = path[person.target];
      double dist = std::hypot(target.x - p.x, target.y - p.y);
      if (dist <= step) {
        if (person.spec.loop) {
          person.target = (person.target + 1) % path.size();
        } else {
          if (person.target + 1 >= path.size()) person.direction = -1;
          if (person.target == 0) person.direction = 1;
          person.target = static_cast<std::size_t>(static_cast<int>(person.target) + person.direction);
        }
        target = path[person.target];
        dist = std::hypot(target.x - p.x, target.y - p.y);
      }
      const double speed = dist > 1e-9 ? person.spec.speed_mps / dist : 0.0;
      person.body->SetLinearVelocity({static_cast<float>((target.x - p.x) * speed),
                                      static_cast<float>((target.y - p.y) * speed)});
    }
  }

  // Sec. 4 of DESIGN.md: wheel speeds of a differential drive move the body; the encoders see
  // the wheels' turns, not the body's motion.
  void Drive() {
    const RobotOptions& r = scenario.robot;
    const OdometryOptions& o = scenario.odometry;
    double v_des = 0.0, w_des = 0.0;
    DesiredCommand(v_des, w_des);
    v_mps += std::clamp(v_des - v_mps, -r.max_accel_mps2 * dt, r.max_accel_mps2 * dt);
    w_radps += std::clamp(w_des - w_radps, -r.max_turn_accel_radps2 * dt, r.max_turn_accel_radps2 * dt);
    w_radps = std::clamp(w_radps, -r.max_turn_rate_radps, r.max_turn_rate_radps);
    // Nominal wheel ground speeds, limited per wheel.
    double left_mps = v_mps - w_radps * r.wheel_base_m / 2.0;
    double right_mps = v_mps + w_radps * r.wheel_base_m / 2.0;
    const double fastest = std::max(std::abs(left_mps), std::abs(right_mps));
    if (fastest > r.max_speed_mps) {
      left_mps *= r.max_speed_mps / fastest;
      right_mps *= r.max_speed_mps / fastest;
    }
    const double left_radps = left_mps / r.wheel_radius_m;
    const double right_radps = right_mps / r.wheel_radius_m;
    const double t = time_s();
    const double left_traction = t < left.slip_until_s ? 1.0 - left.slip_magnitude : 1.0;
    const double right_traction = t < right.slip_until_s ? 1.0 - right.slip_magnitude : 1.0;
    const double true_left_mps = left_radps * r.wheel_radius_m * (1.0 + o.left_radius_error) * left_traction;
    const double true_right_mps = right_radps * r.wheel_radius_m * (1.0 + o.right_radius_error) * right_traction;
    const double true_base_m = r.wheel_base_m * (1.0 + o.wheel_base_error);
    const double v_body = (true_left_mps + true_right_mps) / 2.0;
    const double w_body = (true_right_mps - true_left_mps) / true_base_m;
    // The chord of the arc driven in one step, so that integration is exact without contacts.
    const double theta = robot->GetAngle();
    const double turn = w_body * dt;
    double forward = v_body * dt;
    double sideways = 0.0;
    if (std::abs(turn) > 1e-12) {
      forward = v_body / w_body * std::sin(turn);
      sideways = v_body / w_body * (1.0 - std::cos(turn));
    }
    double vx = (std::cos(theta) * forward - std::sin(theta) * sideways) / dt;
    double vy = (std::sin(theta) * forward + std::cos(theta) * sideways) / dt;
    double w = w_body;
    if (t < bump_until_s - kTimeEpsilonS) {
      vx += bump_velocity.x;
      vy += bump_velocity.y;
      w += bump_turn_radps;
    }
    robot->SetLinearVelocity({static_cast<float>(vx), static_cast<float>(vy)});
    robot->SetAngularVelocity(static_cast<float>(w));

    // Encoders: the wheels turn as driven (slipping or blocked ones too), with noise.
    auto turn_wheel = [&](WheelState& wheel, double radps, Rng& rng) {
      const double angle = radps * dt;
      double noise_rad = 0.0;
      if (o.noise > 0.0) {
        const double travel_m = std::abs(angle) * r.wheel_radius_m;
        noise_rad = rng.Normal(0.0, o.noise * std::sqrt(travel_m)) / r.wheel_radius_m;
      }
      wheel.measured_angle_rad += angle + noise_rad;
    };
    turn_wheel(left, left_radps, encoder_left);
    turn_wheel(right, right_radps, encoder_right);
  }

  void IntegrateOdometry() {
    const RobotOptions& r = scenario.robot;
    const double ticks_per_rad = scenario.odometry.ticks_per_rev / kTwoPi;
    auto ticks = [&](const WheelState& wheel) {
      return static_cast<std::int64_t>(std::floor(wheel.measured_angle_rad * ticks_per_rad)) +
             wheel.spike_ticks;
    };
    const std::int64_t left_ticks = ticks(left);
    const std::int64_t right_ticks = ticks(right);
    const double metres_per_tick = r.wheel_radius_m / ticks_per_rad;
    const double ds_left = static_cast<double>(left_ticks - left.last_ticks) * metres_per_tick;
    const double ds_right = static_cast<double>(right_ticks - right.last_ticks) * metres_per_tick;
    left.last_ticks = left_ticks;
    right.last_ticks = right_ticks;
    const double ds = (ds_left + ds_right) / 2.0;
    const double dtheta = (ds_right - ds_left) / r.wheel_base_m;
    const double mid = odom_pose.theta + dtheta / 2.0;
    odom_pose.x += ds * std::cos(mid);
    odom_pose.y += ds * std::sin(mid);
    odom_pose.theta = dpslam::WrapAngle(odom_pose.theta + dtheta);
  }

  dpslam::MessageStamp Stamp() const { return {time_s(), kHostname, time_s()}; }

  void EmitOdometry(const SimulationSink& sink) {
    const double t = time_s();
    const double elapsed = t - last_odom_record_time_s;
    dpslam::OdometryReading reading;
    reading.odom_T_robot = odom_pose;
    if (elapsed > 0.0) {
      const Pose2 delta = dpslam::Between(last_odom_record_pose, odom_pose);
      reading.translational_velocity_mps = delta.x / elapsed;
      reading.rotational_velocity_radps = delta.theta / elapsed;
      reading.acceleration_mps2 = (reading.translational_velocity_mps - last_odom_tv_mps) / elapsed;
    }
    reading.stamp = Stamp();
    last_odom_tv_mps = reading.translational_velocity_mps;
    last_odom_record_pose = odom_pose;
    last_odom_record_time_s = t;
    if (sink.on_odometry) sink.on_odometry(reading);
  }

  void EmitScan(const SimulationSink& sink) {
    const LaserOptions& l = scenario.laser;
    const Pose2 truth = TruePose();
    const Pose2 robot_T_laser{scenario.robot.laser_offset_m, scenario.robot.laser_offset_y_m, 0.0};
    const Pose2 world_T_laser = truth * robot_T_laser;
    dpslam::LaserScan scan;
    scan.ranges_m.resize(static_cast<std::size_t>(l.beams));
    const double fov = l.fov_deg * kDegToRad;
    scan.start_angle_rad = -fov / 2.0;
    scan.angle_increment_rad = fov / (l.beams - 1);
    scan.max_range_m = l.max_range_m;
    scan.robot_T_laser = robot_T_laser;
    scan.odom_T_robot = odom_pose;
    scan.has_odometry = true;
    scan.logged_laser_pose = odom_pose * robot_T_laser;
    scan.stamp = Stamp();
    // FLASER lines cannot state their geometry; readers take 180 deg with an odd count as
    // beams from -90 to +90 deg. Any other geometry goes out as ROBOTLASER1, which states it.
    const bool flaser_geometry = l.fov_deg == 180.0 && l.beams % 2 == 1;
    scan.kind = flaser_geometry ? dpslam::LaserMessageKind::kFlaser : dpslam::LaserMessageKind::kRobotLaser1;
    scan.fov_rad = fov;
    ClosestHit hit(robot_fixture);
    const b2Vec2 origin = ToB2({world_T_laser.x, world_T_laser.y});
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const double angle = world_T_laser.theta + scan.BeamAngle(i);
      const b2Vec2 end = ToB2({world_T_laser.x + l.max_range_m * std::cos(angle),
                               world_T_laser.y + l.max_range_m * std::sin(angle)});
      hit.Reset();
      world->RayCast(&hit, origin, end);
      const bool returned = hit.fraction() < 1.0f;
      const double true_range = static_cast<double>(hit.fraction()) * l.max_range_m;
      // Every beam draws from each stream, so the streams stay aligned whatever happens.
      const double noisy = l.range_sigma_m > 0.0 ? laser_noise.Normal(true_range, l.range_sigma_m) : true_range;
      const bool dropped = laser_dropout.Bernoulli(l.dropout_rate);
      const bool spurious = laser_spurious.Bernoulli(l.spurious_rate);
      const double spurious_fraction = l.spurious_rate > 0.0 ? laser_spurious.Uniform01() : 0.0;
      double range = noisy;
      if (!returned || dropped || noisy >= l.max_range_m) {
        range = l.max_range_m;
      } else if (spurious) {
        range = 0.05 + spurious_fraction * (true_range - 0.05);
      }
      scan.ranges_m[i] = std::max(range, 0.001);
    }
    if (corrupt_share >= 0.0) {
      for (double& range : scan.ranges_m) {
        if (corrupt_rng.Bernoulli(corrupt_share)) range = corrupt_rng.Uniform(0.02, l.max_range_m);
      }
      corrupt_share = -1.0;
    }
    dpslam::TruePoseReading true_pose;
    true_pose.world_T_robot = truth;
    true_pose.odom_T_robot = odom_pose;
    true_pose.stamp = Stamp();
    if (sink.on_scan) sink.on_scan(scan, true_pose);
  }

  bool Step(const SimulationSink& sink) {
    if (finished) return false;
    const double t = time_s();
    // Scheduled events first, so that a corrupted scan at this time hits this scan.
    while (next_event < pending_events.size() &&
           pending_events[next_event].time_s <= t + kTimeEpsilonS) {
      Apply(pending_events[next_event++], false, sink);
    }
    // Readings due now (the first ones at time 0).
    if (t + kTimeEpsilonS >= static_cast<double>(odometry_count) / scenario.odometry.rate_hz) {
      EmitOdometry(sink);
      ++odometry_count;
    }
    if (t + kTimeEpsilonS >= static_cast<double>(scan_count) / scenario.laser.rate_hz) {
      EmitScan(sink);
      ++scan_count;
    }
    if (IsOver()) {
      finished = true;
      CloseContact(sink);
      return false;
    }
    Drive();
    MovePeople(sink);
    const b2Vec2 before = robot->GetPosition();
    world->Step(static_cast<float>(dt), 8, 3);
    ++step_index;
    const b2Vec2 after = robot->GetPosition();
    const double travelled = std::hypot(after.x - before.x, after.y - before.y);
    distance_m += travelled;
    const Pose2 odom_before = odom_pose;
    IntegrateOdometry();
    TrackContact(travelled, std::hypot(odom_pose.x - odom_before.x, odom_pose.y - odom_before.y),
                 sink);
    RandomEvents(travelled, sink);
    return true;
  }
};

Simulator::Simulator(const Scenario& scenario, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(scenario, seed)) {}

Simulator::~Simulator() = default;

std::vector<dpslam::ParamRecord> Simulator::Params() const {
  const Scenario& s = impl_->scenario;
  const dpslam::MessageStamp stamp{0.0, kHostname, 0.0};
  std::vector<dpslam::ParamRecord> params;
  auto add = [&](const std::string& name, const std::string& value) {
    params.push_back({name, value, stamp});
  };
  add("robot_front_laser_max", FormatNumber(s.laser.max_range_m));
  if (s.robot.laser_offset_param) {
    add("robot_frontlaser_offset", FormatNumber(s.robot.laser_offset_m));
    if (s.robot.laser_offset_y_m != 0.0) {
      add("robot_frontlaser_side_offset", FormatNumber(s.robot.laser_offset_y_m));
    }
  }
  add("robot_frontlaser_fov_deg", FormatNumber(s.laser.fov_deg));
  add("robot_frontlaser_beams", std::to_string(s.laser.beams));
  add("robot_wheel_base", FormatNumber(s.robot.wheel_base_m));
  add("robot_wheel_radius", FormatNumber(s.robot.wheel_radius_m));
  add("robot_width", FormatNumber(2.0 * s.robot.radius_m));
  std::string name = s.name.empty() ? std::string("unnamed") : s.name;
  for (char& c : name) {
    if (c == ' ' || c == '\t') c = '_';  // PARAM values are single tokens
  }
  add("dpsim_scenario", name);
  add("dpsim_seed", std::to_string(impl_->seed));
  add("dpsim_physics_step_s", FormatFixed(s.physics_step_s, 6));
  return params;
}

bool Simulator::Step(const SimulationSink& sink) { return impl_->Step(sink); }

void Simulator::Run(const SimulationSink& sink) {
  while (impl_->Step(sink)) {
  }
}

bool Simulator::done() const { return impl_->finished; }
double Simulator::time_s() const { return impl_->time_s(); }
dpslam::Pose2 Simulator::true_pose() const { return impl_->TruePose(); }
dpslam::Pose2 Simulator::odometry_pose() const { return impl_->odom_pose; }
double Simulator::distance_m() const { return impl_->distance_m; }
bool Simulator::route_completed() const {
  return !impl_->scenario.route || impl_->target_index >= impl_->targets.size();
}

}  // namespace dpsim
