// Private to the scene module: what every importer of a foreign scene format
// needs once it has read its boxes (an estimated facing, the bounds of a set of
// boxes or points), so each format keeps only its own conventions.
#pragma once

#include <vector>

#include "scene/scene.h"

namespace graft::scene::detail {

// A facing for a box whose source gives no surface normal. Objects mostly face
// into the room, so: the horizontal box axis across the object's depth (the
// shorter horizontal extent), pointed towards the room centre's side. An
// estimate: callers set ObjectNode::normal_given = false.
Vec3 estimated_normal(const OrientedBox& box, const Vec3& room_center);

// Axis-aligned bounds grown point by point; a box from them once non-empty.
class Bounds {
 public:
  void add(const Vec3& p);
  void add(const OrientedBox& box);  // its 8 corners
  bool empty() const { return empty_; }
  Vec3 center() const { return 0.5 * (lo_ + hi_); }
  // The bounds as an axis-aligned box, each extent at least `min_extent`.
  OrientedBox box(double min_extent = 1e-3) const;

 private:
  bool empty_ = true;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
};

}  // namespace graft::scene::detail
