#include "scene/import_support.h"

#include <cmath>

namespace graft::scene::detail {

Vec3 estimated_normal(const OrientedBox& box, const Vec3& room_center) {
  const Mat3 axes = box.axes();
  int best = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axes.col(k).z()) > 0.7) continue;  // vertical axis
    if (best < 0 || box.extents[k] < box.extents[best]) best = k;
  }
  if (best < 0) return Vec3::UnitZ();
  Vec3 n(axes(0, best), axes(1, best), 0.0);
  n.normalize();
  const Vec3 to_room(room_center.x() - box.center.x(), room_center.y() - box.center.y(), 0.0);
  return n.dot(to_room) < 0 ? Vec3(-n) : n;
}

void Bounds::add(const Vec3& p) {
  lo_ = empty_ ? p : lo_.cwiseMin(p);
  hi_ = empty_ ? p : hi_.cwiseMax(p);
  empty_ = false;
}

void Bounds::add(const OrientedBox& box) {
  for (const Vec3& corner : box.corners()) add(corner);
}

OrientedBox Bounds::box(double min_extent) const {
  OrientedBox out;
  out.center = center();
  out.extents = (hi_ - lo_).cwiseMax(min_extent);
  return out;
}

}  // namespace graft::scene::detail
