// The geometry that turns detections into graph nodes: the outlier trim, the
// minimum-area box fit, oriented IoU, class-wise NMS and the room footprint.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "scene/detections.h"
#include "scene/import_support.h"

namespace graft::scene {
namespace {

constexpr double kMinExtent = 1e-3;  // a flat or single-point object keeps a volume

// Integer cell coordinates of a point on a grid of `cell` edge, packed into one key.
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellKeyHash {
  size_t operator()(const CellKey& k) const {
    return static_cast<size_t>(k.x * 73856093) ^ static_cast<size_t>(k.y * 19349663) ^
           static_cast<size_t>(k.z * 83492791);
  }
};
CellKey cell_of(const Vec3& p, double cell, bool flat) {
  return {static_cast<std::int64_t>(std::floor(p.x() / cell)), static_cast<std::int64_t>(std::floor(p.y() / cell)),
          flat ? 0 : static_cast<std::int64_t>(std::floor(p.z() / cell))};
}

// Sutherland-Hodgman: `subject` clipped by the convex counter-clockwise `clip`.
std::vector<Vec2> clipped(std::vector<Vec2> subject, const std::vector<Vec2>& clip) {
  const auto cross = [](const Vec2& a, const Vec2& b, const Vec2& p) {
    return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
  };
  for (size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const Vec2& a = clip[i];
    const Vec2& b = clip[(i + 1) % clip.size()];
    std::vector<Vec2> kept;
    for (size_t j = 0; j < subject.size(); ++j) {
      const Vec2& p = subject[j];
      const Vec2& q = subject[(j + 1) % subject.size()];
      const double dp = cross(a, b, p), dq = cross(a, b, q);
      if (dp >= 0) kept.push_back(p);
      if ((dp >= 0) != (dq >= 0)) kept.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    subject = std::move(kept);
  }
  return subject;
}

std::pair<double, double> height_range(const OrientedBox& box) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& c : box.corners()) {
    lo = std::min(lo, c.z());
    hi = std::max(hi, c.z());
  }
  return {lo, hi};
}

}  // namespace

std::vector<Vec3> without_stray_points(const std::vector<Vec3>& points, double gap) {
  // Occupied cubes, each with its vertex count, then their 26-connected groups.
  std::unordered_map<CellKey, size_t, CellKeyHash> cube_of;
  std::vector<CellKey> cubes;
  std::vector<size_t> count;
  std::vector<size_t> point_cube(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const CellKey key = cell_of(points[i], gap, false);
    auto [it, added] = cube_of.emplace(key, cubes.size());
    if (added) {
      cubes.push_back(key);
      count.push_back(0);
    }
    ++count[it->second];
    point_cube[i] = it->second;
  }
  std::vector<size_t> group(cubes.size(), SIZE_MAX);
  size_t best_group = 0, best_count = 0, groups = 0;
  std::vector<size_t> stack;
  for (size_t start = 0; start < cubes.size(); ++start) {
    if (group[start] != SIZE_MAX) continue;
    size_t members = 0;
    group[start] = groups;
    stack.assign(1, start);
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      members += count[c];
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = cube_of.find({cubes[c].x + dx, cubes[c].y + dy, cubes[c].z + dz});
            if (it == cube_of.end() || group[it->second] != SIZE_MAX) continue;
            group[it->second] = groups;
            stack.push_back(it->second);
          }
    }
    if (members > best_count) {  // ties: the group met first (lowest vertex index)
      best_count = members;
      best_group = groups;
    }
    ++groups;
  }
  std::vector<Vec3> kept;
  kept.reserve(best_count);
  for (size_t i = 0; i < points.size(); ++i) {
    if (group[point_cube[i]] == best_group) kept.push_back(points[i]);
  }
  return kept;
}

OrientedBox fit_gravity_aligned_box(const std::vector<Vec3>& points) {
  double z_lo = INFINITY, z_hi = -INFINITY;
  std::vector<Vec2> flat;
  flat.reserve(points.size());
  for (const Vec3& p : points) {
    z_lo = std::min(z_lo, p.z());
    z_hi = std::max(z_hi, p.z());
    flat.emplace_back(p.x(), p.y());
  }
  const std::vector<Vec2> hull = geometry::convex_hull(std::move(flat));
  // Rotating calipers: the best rectangle has a side on some hull edge.
  double best_area = INFINITY, best_yaw = 0.0;
  Vec2 best_lo = hull.empty() ? Vec2::Zero() : hull[0], best_hi = best_lo;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Vec2 edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() == 0) continue;
    double yaw = std::atan2(edge.y(), edge.x());
    // The same rectangle for yaw + k*pi/2: report it in [0, pi/2).
    yaw = std::fmod(yaw, M_PI / 2);
    if (yaw < 0) yaw += M_PI / 2;
    if (yaw > M_PI / 2 - 1e-12) yaw = 0;
    const Vec2 u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
    Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const Vec2& p : hull) {
      const Vec2 q(p.dot(u), p.dot(v));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const double area = (hi - lo).prod();
    if (area < best_area - 1e-12) {
      best_area = area;
      best_yaw = yaw;
      best_lo = lo;
      best_hi = hi;
    }
  }
  const Vec2 u(std::cos(best_yaw), std::sin(best_yaw)), v(-u.y(), u.x());
  const Vec2 mid = 0.5 * (best_lo + best_hi);
  OrientedBox box;
  const Vec2 center = mid.x() * u + mid.y() * v;
  box.center = Vec3(center.x(), center.y(), 0.5 * (z_lo + z_hi));
  box.extents = Vec3(best_hi.x() - best_lo.x(), best_hi.y() - best_lo.y(), z_hi - z_lo).cwiseMax(kMinExtent);
  box.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(best_yaw, Vec3::UnitZ()));
  return box;
}

double oriented_iou(const OrientedBox& a, const OrientedBox& b) {
  const auto [a_lo, a_hi] = height_range(a);
  const auto [b_lo, b_hi] = height_range(b);
  const double height = std::min(a_hi, b_hi) - std::max(a_lo, b_lo);
  if (height <= 0) return 0.0;
  const std::vector<Vec2> overlap = clipped(geometry::footprint(a), geometry::footprint(b));
  const double inter = overlap.size() < 3 ? 0.0 : geometry::polygon_area(overlap) * height;
  const double uni = a.extents.prod() + b.extents.prod() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<Detection> suppress_duplicates(const std::vector<Detection>& detections, double iou) {
  std::vector<size_t> order(detections.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return detections[x].score > detections[y].score; });
  std::vector<bool> kept(detections.size(), false);
  std::vector<size_t> survivors;
  for (size_t i : order) {
    const bool duplicate = std::any_of(survivors.begin(), survivors.end(), [&](size_t s) {
      return detections[s].label == detections[i].label && oriented_iou(detections[s].box, detections[i].box) > iou;
    });
    if (duplicate) continue;
    survivors.push_back(i);
    kept[i] = true;
  }
  std::vector<Detection> out;
  for (size_t i = 0; i < detections.size(); ++i) {
    if (kept[i]) out.push_back(detections[i]);
  }
  return out;
}

RoomNode room_from_footprint(const std::vector<Vec3>& points, double cell_size) {
  RoomNode room;
  room.id = "room_0";
  room.label = "room";
  room.box = fit_gravity_aligned_box(points);
  std::unordered_set<CellKey, CellKeyHash> occupied;
  for (const Vec3& p : points) occupied.insert(cell_of(p, cell_size, true));
  room.floor_area = static_cast<double>(occupied.size()) * cell_size * cell_size;
  return room;
}

}  // namespace graft::scene
