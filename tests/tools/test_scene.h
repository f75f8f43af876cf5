// A small hand-built scene with known answers, shared by the tools tests.
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "common/error.h"
#include "scene/scene.h"

namespace graft::tools::testing {

inline scene::ObjectNode make_object(const std::string& id, const std::string& label, geometry::Vec3 center,
                                     geometry::Vec3 extents, double yaw_degrees = 0.0,
                                     const std::string& room_id = "kitchen") {
  scene::ObjectNode object;
  object.id = id;
  object.label = label;
  object.room_id = room_id;
  object.box.center = center;
  object.box.extents = extents;
  object.box.world_from_box =
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_degrees * M_PI / 180.0, geometry::Vec3::UnitZ()));
  return object;
}

// Two rooms side by side: a 4 x 5 m kitchen (L-shaped floor polygon of 19 m^2)
// and a 3 x 3 m box-only hall; a third, "attic", carries only a given area.
// Objects (axis-aligned unless said):
//   table  1.6 x 0.9 x 0.75 at (2, 2)          sofa 2.0 x 0.9 x 0.8 at (2, 4.45)
//   chair_1 beside the table (x gap 0.3), chair_2 far away, chair_3 rotated 45 deg
//   tv (label "TV"), trash can (label "Trash_Can"), a cup on the table (touching).
inline scene::Scene kitchen_scene() {
  scene::SceneBuilder s;
  s.id() = "test_kitchen";
  s.source_format() = "graft.scene/1";

  scene::RoomNode kitchen;
  kitchen.id = "kitchen";
  kitchen.label = "kitchen";
  kitchen.box.center = {2, 2.5, 1.3};
  kitchen.box.extents = {4, 5, 2.6};
  kitchen.polygon = {{0, 0}, {4, 0}, {4, 5}, {1, 5}, {1, 4}, {0, 4}};  // 4 x 5 less a 1 x 1 corner
  s.rooms().push_back(kitchen);
  scene::RoomNode hall;
  hall.id = "hall";
  hall.label = "hall";
  hall.box.center = {5.5, 1.5, 1.25};
  hall.box.extents = {3, 3, 2.5};
  s.rooms().push_back(hall);
  scene::RoomNode attic;
  attic.id = "attic";
  attic.label = "attic";
  attic.box.center = {2, 2, 4};
  attic.box.extents = {4, 4, 1.5};
  attic.floor_area = 12.5;
  s.rooms().push_back(attic);

  s.objects().push_back(make_object("table_1", "table", {2, 2, 0.375}, {1.6, 0.9, 0.75}));
  s.objects().push_back(make_object("sofa_1", "sofa", {2, 4.45, 0.4}, {2.0, 0.9, 0.8}));
  // Table spans x in [1.2, 2.8]; chair_1 spans x in [3.1, 3.6]: 0.3 m apart.
  s.objects().push_back(make_object("chair_1", "chair", {3.35, 2, 0.45}, {0.5, 0.5, 0.9}));
  s.objects().push_back(make_object("chair_2", "chair", {0.5, 0.5, 0.45}, {0.5, 0.5, 0.9}));
  s.objects().push_back(make_object("chair_3", "chair", {5.5, 1.5, 0.45}, {0.5, 0.5, 0.9}, 45.0, "hall"));
  s.objects().push_back(make_object("tv_1", "TV", {3.9, 4.0, 1.2}, {0.1, 1.2, 0.7}));
  s.objects().push_back(make_object("bin_1", "Trash_Can", {0.3, 3.5, 0.3}, {0.3, 0.3, 0.6}));
  // The cup stands on the table top (z = 0.75): touching, distance 0.
  s.objects().push_back(make_object("cup_1", "cup", {2.2, 2.1, 0.8}, {0.08, 0.08, 0.1}));
  s.declared_counts()["cup"] = 4;  // a source may declare more than it has boxes for
  s.vocabulary() = std::make_shared<const scene::ClassVocabulary>(
      scene::ClassVocabulary::with_default_synonyms());
  return s.build();
}

// Runs f and returns the graft::Error it throws; fails the test otherwise.
template <typename F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected a graft::Error";
  return Error(ErrorKind::Internal, "no error thrown");
}

}  // namespace graft::tools::testing
