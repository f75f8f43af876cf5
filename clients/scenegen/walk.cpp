// The hand-held camera walk: smooth path through stops, smooth heading turns,
// and a seeded shake. Randomness comes from the raw std::mt19937_64 stream
// (specified bit for bit by the standard), not from std distributions (whose
// output differs between standard libraries), so a seed gives the same scene
// everywhere.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "common/error.h"
#include "scenegen.h"

namespace graft::scenegen {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEyeHeight = 1.45;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double unit = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // [0,1)
  return lo + (hi - lo) * unit;
}

// Slow shake of one channel: three sinusoids of random frequency and phase.
struct Shake {
  double amplitude[3], frequency[3], phase[3];
  Shake(std::mt19937_64& rng, double scale) {
    for (int k = 0; k < 3; ++k) {
      amplitude[k] = scale * uniform(rng, 0.3, 1.0) / 3.0;
      frequency[k] = uniform(rng, 0.15, 1.2);  // Hz: hand tremor and sway, not vibration
      phase[k] = uniform(rng, 0.0, 2 * kPi);
    }
  }
  double at(double t) const {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += amplitude[k] * std::sin(2 * kPi * frequency[k] * t + phase[k]);
    return v;
  }
};

Vec3 catmull_rom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return 0.5 * (2 * p1 + (p2 - p0) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u2 +
                (3 * p1 - p0 - 3 * p2 + p3) * u3);
}

double wrap_angle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

struct Heading {
  double yaw = 0, pitch = 0;
};
Heading heading_towards(const Vec3& from, const Vec3& to) {
  const Vec3 d = to - from;
  const double horizontal = std::hypot(d.x(), d.y());
  Heading h;
  h.yaw = std::atan2(d.y(), d.x());
  // A person holding a phone tilts it moderately; never straight down or up.
  h.pitch = std::clamp(std::atan2(d.z(), horizontal), -50.0 * kPi / 180, 20.0 * kPi / 180);
  return h;
}

// world_from_cam for an OpenCV camera (x right, y down, z forward).
geometry::Mat3 camera_rotation(double yaw, double pitch, double roll) {
  const Vec3 forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  const Vec3 right0 = forward.cross(Vec3::UnitZ()).normalized();
  const Vec3 down0 = forward.cross(right0);
  const Vec3 right = std::cos(roll) * right0 + std::sin(roll) * down0;
  const Vec3 down = forward.cross(right);
  geometry::Mat3 r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  return r;
}

}  // namespace

std::vector<scene::Frame> plan_walk(const std::vector<Viewpoint>& stops, const WalkOptions& options) {
  if (stops.empty()) throw Error(ErrorKind::BadArgument, "walk: at least one stop is needed");
  if (options.frame_interval_s <= 0 || options.walk_speed <= 0 || options.turn_rate <= 0)
    throw Error(ErrorKind::BadArgument, "walk: frame interval, speed and turn rate must be positive");
  std::vector<Heading> headings;
  for (const Viewpoint& s : stops) headings.push_back(heading_towards(s.position, s.look_at));

  // Timeline: dwell at stop 0, move 0->1, dwell at 1, ... dwell at the last.
  struct Phase {
    size_t stop;     // the stop we are at or leaving
    bool moving;
    double start, duration;
  };
  std::vector<Phase> phases;
  double clock = 0;
  for (size_t i = 0; i < stops.size(); ++i) {
    if (stops[i].dwell_s > 0) {
      phases.push_back({i, false, clock, stops[i].dwell_s});
      clock += stops[i].dwell_s;
    }
    if (i + 1 < stops.size()) {
      const double length = (stops[i + 1].position - stops[i].position).norm();
      const double turn = std::max(std::abs(wrap_angle(headings[i + 1].yaw - headings[i].yaw)),
                                   std::abs(headings[i + 1].pitch - headings[i].pitch));
      // Ease-in/ease-out peaks at 1.5x the mean speed; keep the peak realistic.
      const double duration = std::max({0.5, 1.5 * length / options.walk_speed, 1.5 * turn / options.turn_rate});
      phases.push_back({i, true, clock, duration});
      clock += duration;
    }
  }
  const double total = clock;

  std::mt19937_64 rng(options.seed);
  const Shake shake_x(rng, 0.012), shake_y(rng, 0.012), shake_z(rng, 0.010);
  const double degree = kPi / 180;
  const Shake shake_yaw(rng, 1.0 * degree), shake_pitch(rng, 0.8 * degree), shake_roll(rng, 1.5 * degree);

  std::vector<scene::Frame> frames;
  size_t phase = 0;
  for (int index = 0;; ++index) {
    const double t = index * options.frame_interval_s;
    if (t > total + 1e-9) break;
    while (phase + 1 < phases.size() && t >= phases[phase + 1].start) ++phase;
    const Phase& p = phases[phase];
    const size_t i = p.stop;
    Vec3 position = stops[i].position;
    Heading h = headings[i];
    if (p.moving) {
      const double u = std::clamp((t - p.start) / p.duration, 0.0, 1.0);
      const double e = u * u * (3 - 2 * u);  // smoothstep: the walker slows into each stop
      const Vec3& p0 = stops[i == 0 ? 0 : i - 1].position;
      const Vec3& p3 = stops[std::min(i + 2, stops.size() - 1)].position;
      position = catmull_rom(p0, stops[i].position, stops[i + 1].position, p3, e);
      h.yaw = headings[i].yaw + e * wrap_angle(headings[i + 1].yaw - headings[i].yaw);
      h.pitch = headings[i].pitch + e * (headings[i + 1].pitch - headings[i].pitch);
    }
    position += Vec3(shake_x.at(t), shake_y.at(t), shake_z.at(t));
    scene::Frame frame;
    frame.index = index;
    frame.timestamp = t;
    frame.camera.world_from_cam_rotation =
        camera_rotation(h.yaw + shake_yaw.at(t), h.pitch + shake_pitch.at(t), shake_roll.at(t));
    frame.camera.center = position;
    frame.camera.fx = options.camera.fx;
    frame.camera.fy = options.camera.fy;
    frame.camera.cx = options.camera.cx;
    frame.camera.cy = options.camera.cy;
    frame.camera.width = options.camera.width;
    frame.camera.height = options.camera.height;
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d.png", index);
    frame.image_path = name;
    frames.push_back(frame);
  }
  return frames;
}

std::vector<Viewpoint> apartment_tour(const Apartment& apartment) {
  auto at = [](double x, double y) { return Vec3(x, y, kEyeHeight); };
  auto object = [&](const std::string& id) { return apartment.scene.get_object(id).box.center; };
  // While passing a doorway the walker looks where they are going.
  auto ahead = [](double x, double y) { return Vec3(x, y, kEyeHeight - 0.4); };
  return {
      // Living room: sofa corner first, then the tv wall, shelf, dining and kitchen.
      {at(3.4, 2.3), object("sofa"), 1.0},
      {at(3.2, 1.9), object("armchair"), 0.5},
      {at(3.3, 1.6), object("tv"), 1.0},
      {at(3.6, 2.0), object("bookshelf"), 0.5},
      {at(3.6, 2.4), object("dining_table"), 0.5},
      {at(3.4, 3.1), object("stove"), 0.5},
      {at(3.5, 3.9), object("fridge"), 0.5},
      {at(3.7, 4.2), object("sink_kitchen"), 0.5},
      // Through the door into the hallway.
      {at(5.0, 4.5), ahead(8.0, 4.5), 0.0},
      {at(6.6, 4.5), ahead(9.0, 4.7), 0.0},
      {at(7.3, 4.8), object("toilet"), 0.5},
      // Bathroom: the tub from the doorway, then the basin from inside.
      {at(7.6, 4.85), object("bathtub"), 0.5},
      {at(8.7, 4.7), object("sink_bathroom"), 0.5},
      // Back through the hallway into the bedroom.
      {at(7.2, 4.6), ahead(6.9, 2.0), 0.0},
      {at(6.95, 3.3), ahead(7.8, 1.5), 0.0},
      {at(7.3, 2.9), object("bed"), 1.0},
      {at(7.4, 2.6), object("lamp_bed_1"), 0.5},
      {at(7.4, 3.1), object("wardrobe"), 0.5},  // a step back frames all 2 m of it
      {at(7.7, 2.3), object("desk"), 0.5},
      {at(7.6, 2.8), object("plant_bedroom"), 0.5},
  };
}

}  // namespace graft::scenegen
