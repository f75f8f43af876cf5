// The furnished apartment: rooms, walls with door openings, and furniture of
// realistic sizes. Plan (metres, z up): living room with kitchen area
// x[0,6] y[0,5.5]; bedroom x[6,10] y[0,3.6]; hallway x[6,8] y[3.6,5.5];
// bathroom x[8,10] y[3.6,5.5]; ceiling at 2.6 m.
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "scenegen.h"

namespace graft::scenegen {
namespace {

constexpr double kCeiling = 2.6;
constexpr double kWall = 0.1;  // wall thickness
constexpr double kPi = 3.14159265358979323846;

// Named colours (BGR) shared by the renderer and the "color" attribute, so a
// frame shows the colour the graph states.
const std::map<std::string, cv::Vec3b>& palette() {
  static const std::map<std::string, cv::Vec3b> colours = {
      {"red", {40, 40, 200}},      {"green", {60, 150, 50}},    {"blue", {180, 90, 30}},
      {"brown", {40, 80, 130}},    {"black", {35, 35, 35}},     {"white", {235, 235, 235}},
      {"silver", {190, 185, 180}}, {"grey", {120, 120, 120}},   {"yellow", {40, 200, 230}},
      {"beige", {160, 200, 220}},  {"navy", {90, 40, 20}},      {"orange", {30, 130, 240}},
      {"purple", {140, 50, 120}},  {"teal", {140, 140, 30}},    {"pink", {180, 150, 240}},
  };
  return colours;
}

struct Furniture {
  const char* id;
  const char* label;
  const char* room;
  Vec3 center;
  Vec3 extents;       // w (box x), d (box y), h (box z)
  double yaw_deg;     // rotation about world z; the box's +y axis is the object's front
  const char* colour;
  const char* material;
  bool front_up;      // tables and beds: the normal is the top surface
};

// Furniture of real sizes; every box stands on the floor or on the box below it
// with a 1 mm gap, and none overlaps another or a wall.
const std::vector<Furniture>& furniture() {
  static const std::vector<Furniture> items = {
      // Kitchen area (north-west of the living room), fronts facing south (-y).
      {"fridge", "refrigerator", "living_room", {0.45, 5.1, 0.9}, {0.7, 0.7, 1.8}, 180, "silver", "metal", false},
      {"stove", "stove", "living_room", {1.19, 5.15, 0.45}, {0.6, 0.6, 0.9}, 180, "black", "metal", false},
      {"counter", "kitchen cabinet", "living_room", {2.4, 5.15, 0.45}, {1.8, 0.6, 0.9}, 180, "white", "wood", false},
      {"sink_kitchen", "sink", "living_room", {2.0, 5.15, 0.951}, {0.6, 0.45, 0.1}, 180, "silver", "metal", true},
      {"microwave", "microwave", "living_room", {2.9, 5.2, 1.051}, {0.5, 0.35, 0.3}, 180, "black", "metal", false},
      // Dining.
      {"dining_table", "table", "living_room", {2.0, 3.7, 0.375}, {1.4, 0.8, 0.75}, 0, "brown", "wood", true},
      {"chair_1", "chair", "living_room", {1.6, 2.9, 0.45}, {0.45, 0.5, 0.9}, 0, "black", "wood", false},
      {"chair_2", "chair", "living_room", {2.4, 2.9, 0.45}, {0.45, 0.5, 0.9}, 0, "black", "wood", false},
      {"chair_3", "chair", "living_room", {1.6, 4.5, 0.45}, {0.45, 0.5, 0.9}, 180, "black", "wood", false},
      {"chair_4", "chair", "living_room", {2.4, 4.5, 0.45}, {0.45, 0.5, 0.9}, 180, "black", "wood", false},
      // Living area: sofa on the west wall facing east, tv on the east wall facing west.
      {"sofa", "sofa", "living_room", {0.5, 1.3, 0.425}, {2.1, 0.9, 0.85}, -90, "red", "fabric", false},
      {"coffee_table", "coffee table", "living_room", {1.65, 1.3, 0.225}, {1.1, 0.6, 0.45}, 90, "brown", "wood", true},
      {"armchair", "armchair", "living_room", {2.6, 0.65, 0.45}, {0.85, 0.85, 0.9}, 20, "green", "fabric", false},
      {"tv_stand", "tv stand", "living_room", {5.75, 1.3, 0.25}, {1.6, 0.4, 0.5}, 90, "white", "wood", false},
      {"tv", "tv", "living_room", {5.8, 1.3, 0.851}, {1.2, 0.08, 0.7}, 90, "black", "plastic", false},
      {"lamp_floor", "lamp", "living_room", {0.35, 2.75, 0.8}, {0.35, 0.35, 1.6}, 0, "yellow", "metal", false},
      {"plant_living", "plant", "living_room", {5.0, 0.35, 0.5}, {0.45, 0.45, 1.0}, 0, "green", "plant", false},
      {"bookshelf", "bookshelf", "living_room", {3.9, 0.2, 0.9}, {1.0, 0.35, 1.8}, 0, "brown", "wood", false},
      {"side_table", "side table", "living_room", {0.35, 3.25, 0.275}, {0.45, 0.45, 0.55}, 0, "white", "wood", true},
      // Hallway.
      {"shoe_rack", "shoe rack", "hallway", {7.0, 5.3, 0.25}, {0.9, 0.3, 0.5}, 180, "grey", "metal", false},
      {"plant_hallway", "plant", "hallway", {7.75, 3.9, 0.45}, {0.35, 0.35, 0.9}, 0, "green", "plant", false},
      // Bathroom.
      {"bathtub", "bathtub", "bathroom", {8.85, 4.0, 0.275}, {1.6, 0.7, 0.55}, 0, "white", "ceramic", false},
      {"toilet", "toilet", "bathroom", {9.62, 4.95, 0.4}, {0.4, 0.65, 0.8}, 90, "white", "ceramic", false},
      {"sink_bathroom", "sink", "bathroom", {8.55, 5.27, 0.425}, {0.6, 0.45, 0.85}, 180, "beige", "ceramic", false},
      {"trash_can", "trash can", "bathroom", {9.8, 4.5, 0.2}, {0.25, 0.25, 0.4}, 0, "blue", "plastic", false},
      // Bedroom: bed head against the east wall.
      {"bed", "bed", "bedroom", {8.95, 1.6, 0.275}, {1.6, 2.0, 0.55}, 90, "navy", "fabric", true},
      {"nightstand_1", "nightstand", "bedroom", {9.7, 0.5, 0.275}, {0.45, 0.4, 0.55}, 90, "brown", "wood", false},
      {"nightstand_2", "nightstand", "bedroom", {9.7, 2.7, 0.275}, {0.45, 0.4, 0.55}, 90, "brown", "wood", false},
      {"lamp_bed_1", "lamp", "bedroom", {9.7, 0.5, 0.751}, {0.25, 0.25, 0.4}, 0, "orange", "fabric", false},
      {"lamp_bed_2", "lamp", "bedroom", {9.7, 2.7, 0.751}, {0.25, 0.25, 0.4}, 0, "orange", "fabric", false},
      {"wardrobe", "wardrobe", "bedroom", {6.8, 0.35, 1.0}, {1.2, 0.6, 2.0}, 0, "white", "wood", false},
      {"desk", "desk", "bedroom", {6.35, 1.7, 0.375}, {1.2, 0.6, 0.75}, -90, "brown", "wood", true},
      {"chair_5", "chair", "bedroom", {6.95, 1.7, 0.45}, {0.5, 0.5, 0.9}, 90, "teal", "fabric", false},
      {"laptop", "laptop", "bedroom", {6.35, 1.7, 0.761}, {0.34, 0.24, 0.02}, -90, "grey", "metal", false},
      {"plant_bedroom", "plant", "bedroom", {9.7, 3.25, 0.5}, {0.45, 0.45, 1.0}, 0, "green", "plant", false},
  };
  return items;
}

struct RoomSpec {
  const char* id;
  const char* label;
  double x0, y0, x1, y1;
};
const RoomSpec kRooms[] = {
    {"living_room", "living room", 0, 0, 6, 5.5},
    {"bedroom", "bedroom", 6, 0, 10, 3.6},
    {"hallway", "hallway", 6, 3.6, 8, 5.5},
    {"bathroom", "bathroom", 8, 3.6, 10, 5.5},
};

Eigen::Quaterniond yaw(double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kPi / 180.0, Vec3::UnitZ()));
}

OrientedBox axis_box(double x0, double y0, double z0, double x1, double y1, double z1) {
  OrientedBox box;
  box.center = Vec3((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
  box.extents = Vec3(x1 - x0, y1 - y0, z1 - z0);
  return box;
}

// A wall along x (at y) or along y (at x) from a to b, with door openings
// [lo, hi] cut out; exterior walls sit outside the rooms, interior ones are
// centred on the boundary.
void add_wall(std::vector<Surface>& out, bool along_x, double at, double a, double b,
              std::vector<std::pair<double, double>> doors) {
  static const cv::Vec3b kWallColour(200, 215, 225);
  double start = a;
  doors.push_back({b, b});
  for (const auto& [lo, hi] : doors) {
    if (lo > start) {
      Surface wall;
      const auto walls = std::count_if(out.begin(), out.end(),
                                       [](const Surface& x) { return x.id.rfind("wall_", 0) == 0; });
      wall.id = "wall_" + std::to_string(walls + 1);
      wall.colour_bgr = kWallColour;
      wall.box = along_x ? axis_box(start, at - kWall / 2, 0, lo, at + kWall / 2, kCeiling)
                         : axis_box(at - kWall / 2, start, 0, at + kWall / 2, lo, kCeiling);
      out.push_back(wall);
    }
    start = hi;
  }
}

}  // namespace

Apartment build_apartment() {
  Apartment apt;
  scene::SceneBuilder s;
  s.id() = "apartment";
  s.dataset() = "graft-scenegen";
  const OrientedBox whole = axis_box(0, 0, 0, 10, 5.5, kCeiling);
  s.building() = scene::BuildingNode{"building_0", "building", whole};
  s.floors().push_back(scene::FloorNode{"floor_0", "floor", "building_0", whole});
  for (const RoomSpec& r : kRooms) {
    scene::RoomNode room;
    room.id = r.id;
    room.label = r.label;
    room.floor_id = "floor_0";
    room.box = axis_box(r.x0, r.y0, 0, r.x1, r.y1, kCeiling);
    room.polygon = {Vec2(r.x0, r.y0), Vec2(r.x1, r.y0), Vec2(r.x1, r.y1), Vec2(r.x0, r.y1)};
    s.rooms().push_back(room);
  }
  for (const Furniture& f : furniture()) {
    scene::ObjectNode o;
    o.id = f.id;
    o.label = f.label;
    o.room_id = f.room;
    o.box.center = f.center;
    o.box.extents = f.extents;
    o.box.world_from_box = yaw(f.yaw_deg);
    const Vec3 front = o.box.world_from_box * Vec3::UnitY();
    o.normal = f.front_up ? Vec3::UnitZ() : Vec3(front.x(), front.y(), 0.0).normalized();
    o.normal_given = true;  // authored with the furniture, not estimated
    o.attributes = nlohmann::json{{"color", f.colour}, {"material", f.material}}.dump();
    s.objects().push_back(o);
    apt.surfaces.push_back(Surface{o.id, o.box, palette().at(f.colour), true});
  }
  // Floor slab and ceiling slab span the whole plan, walls included.
  apt.surfaces.push_back(Surface{"floor", axis_box(-kWall, -kWall, -0.1, 10 + kWall, 5.5 + kWall, 0),
                                 cv::Vec3b(150, 170, 185), false});
  apt.surfaces.push_back(Surface{"ceiling",
                                 axis_box(-kWall, -kWall, kCeiling, 10 + kWall, 5.5 + kWall, kCeiling + 0.1),
                                 cv::Vec3b(245, 245, 245), false});
  // Exterior walls (outside the rooms) and interior walls with doors.
  add_wall(apt.surfaces, true, -kWall / 2, -kWall, 10 + kWall, {});
  add_wall(apt.surfaces, true, 5.5 + kWall / 2, -kWall, 10 + kWall, {});
  add_wall(apt.surfaces, false, -kWall / 2, 0, 5.5, {});
  add_wall(apt.surfaces, false, 10 + kWall / 2, 0, 5.5, {});
  add_wall(apt.surfaces, false, 6, 0, 5.5, {{4.0, 5.0}});        // living room | hallway door
  add_wall(apt.surfaces, true, 3.6, 6 + kWall / 2, 10, {{6.5, 7.4}});  // hallway | bedroom door
  add_wall(apt.surfaces, false, 8, 3.6 + kWall / 2, 5.5, {{4.45, 5.2}});  // hallway | bathroom door
  apt.scene = std::move(s).build();
  return apt;
}

}  // namespace graft::scenegen
