// Frame rendering and ray casting over the same boxes. Drawing order: for two
// disjoint boxes a separating plane exists; the box on the camera's side of it
// can hide the other but not the reverse, so the other is drawn first. This
// gives exact hidden-surface removal for non-overlapping boxes (touching is
// fine), which is what lets tests check pixels against ray casts.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "scenegen.h"

namespace graft::scenegen {
namespace {

constexpr double kNear = 0.01;  // metres; faces are clipped at this depth
constexpr int kShift = 4;       // sub-pixel bits for cv::fillConvexPoly

// Corner ids of face f, in cyclic order (corner bit k set = + side on axis k).
std::array<int, 4> face_corners(int face) {
  const int axis = face / 2, side = face % 2;
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  std::array<int, 4> ids{};
  const int cyc[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) ids[k] = (side << axis) | (cyc[k][0] << b) | (cyc[k][1] << c);
  return ids;
}

Vec3 face_normal(const OrientedBox& box, int face) {
  const Vec3 axis = box.axes().col(face / 2);
  return face % 2 ? axis : -axis;
}

// Interval of the box projected on a unit-free axis.
std::pair<double, double> project_box(const OrientedBox& box, const Vec3& axis) {
  const geometry::Mat3 r = box.axes();
  const Vec3 h = box.half_extents();
  const double c = box.center.dot(axis);
  double radius = 0;
  for (int k = 0; k < 3; ++k) radius += h[k] * std::abs(r.col(k).dot(axis));
  return {c - radius, c + radius};
}

// +1: a may hide b (a is on the camera side of a separating plane), -1: b may
// hide a, 0: no separating plane (the boxes overlap).
int occlusion_side(const OrientedBox& a, const OrientedBox& b, const Vec3& eye) {
  const geometry::Mat3 ra = a.axes(), rb = b.axes();
  std::vector<Vec3> axes;
  for (int i = 0; i < 3; ++i) axes.push_back(ra.col(i));
  for (int i = 0; i < 3; ++i) axes.push_back(rb.col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec3 c = ra.col(i).cross(rb.col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  constexpr double kTouch = 1e-6;
  for (const Vec3& axis : axes) {
    const auto [a0, a1] = project_box(a, axis);
    const auto [b0, b1] = project_box(b, axis);
    const double e = eye.dot(axis);
    if (a1 <= b0 + kTouch) return e < 0.5 * (a1 + b0) ? +1 : -1;
    if (b1 <= a0 + kTouch) return e > 0.5 * (b1 + a0) ? +1 : -1;
  }
  return 0;
}

// The box's outline on the image: the convex hull of its part in front of
// the near plane, projected (corners in front plus edge crossings of the plane).
std::vector<Vec2> silhouette(const OrientedBox& box, const PinholeCamera& camera) {
  const auto corners = box.corners();
  std::array<Vec3, 8> cam;
  for (int i = 0; i < 8; ++i) cam[i] = camera.cam_from_world(corners[i]);
  std::vector<Vec3> kept;
  for (int i = 0; i < 8; ++i) {
    if (cam[i].z() >= kNear) kept.push_back(cam[i]);
    for (int axis = 0; axis < 3; ++axis) {
      const int j = i | (1 << axis);
      if (j == i) continue;
      const Vec3 &p = cam[i], &q = cam[j];
      if ((p.z() >= kNear) != (q.z() >= kNear)) kept.push_back(p + (q - p) * ((kNear - p.z()) / (q.z() - p.z())));
    }
  }
  std::vector<Vec2> pixels;
  for (const Vec3& p : kept) pixels.emplace_back(camera.fx * p.x() / p.z() + camera.cx, camera.fy * p.y() / p.z() + camera.cy);
  return geometry::convex_hull(pixels);
}

// True when two convex outlines share interior points (2D separating axes).
bool outlines_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.size() < 3 || b.size() < 3) return false;
  for (const auto* poly : {&a, &b}) {
    for (size_t i = 0; i < poly->size(); ++i) {
      const Vec2 edge = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Vec2 normal(-edge.y(), edge.x());
      double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
      for (const Vec2& p : a) a0 = std::min(a0, p.dot(normal)), a1 = std::max(a1, p.dot(normal));
      for (const Vec2& p : b) b0 = std::min(b0, p.dot(normal)), b1 = std::max(b1, p.dot(normal));
      if (a1 <= b0 || b1 <= a0) return false;
    }
  }
  return true;
}

// Back-to-front order: Kahn's algorithm on "must be drawn before" between
// boxes whose outlines overlap on the image (others may go in any order),
// taking the farthest ready box first; overlapping boxes (and any cycle) fall
// back to distance.
std::vector<size_t> drawing_order(const std::vector<Surface>& surfaces, const std::vector<size_t>& live,
                                  const PinholeCamera& camera) {
  const Vec3& eye = camera.center;
  const size_t n = live.size();
  std::vector<std::vector<size_t>> after(n);  // after[i]: boxes to draw after i
  std::vector<int> pending(n, 0);             // boxes that must precede i
  std::vector<double> distance(n);
  std::vector<std::vector<Vec2>> outline(n);
  for (size_t i = 0; i < n; ++i) {
    distance[i] = (surfaces[live[i]].box.closest_point(eye) - eye).norm();
    outline[i] = silhouette(surfaces[live[i]].box, camera);
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (!outlines_overlap(outline[i], outline[j])) continue;
      const int side = occlusion_side(surfaces[live[i]].box, surfaces[live[j]].box, eye);
      if (side == 0) continue;
      const size_t front = side > 0 ? i : j, back = side > 0 ? j : i;
      after[back].push_back(front);
      ++pending[front];
    }
  std::vector<size_t> order;
  std::vector<bool> done(n, false);
  while (order.size() < n) {
    size_t pick = n;
    for (size_t i = 0; i < n; ++i)
      if (!done[i] && pending[i] == 0 && (pick == n || distance[i] > distance[pick])) pick = i;
    if (pick == n)  // a cycle: break it at the farthest remaining box
      for (size_t i = 0; i < n; ++i)
        if (!done[i] && (pick == n || distance[i] > distance[pick])) pick = i;
    done[pick] = true;
    order.push_back(live[pick]);
    for (size_t k : after[pick]) --pending[k];
  }
  return order;
}

// Sutherland-Hodgman clip of a camera-space polygon to z >= kNear.
std::vector<Vec3> clip_near(const std::vector<Vec3>& polygon) {
  std::vector<Vec3> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& p = polygon[i];
    const Vec3& q = polygon[(i + 1) % polygon.size()];
    const bool p_in = p.z() >= kNear, q_in = q.z() >= kNear;
    if (p_in) out.push_back(p);
    if (p_in != q_in) out.push_back(p + (q - p) * ((kNear - p.z()) / (q.z() - p.z())));
  }
  return out;
}

}  // namespace

cv::Vec3b face_colour(const Surface& surface, int face) {
  static const Vec3 light = Vec3(0.4, 0.6, 1.0).normalized();
  const double shade = 0.62 + 0.38 * std::max(0.0, face_normal(surface.box, face).dot(light));
  cv::Vec3b c;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<uchar>(std::lround(surface.colour_bgr[k] * shade));
  return c;
}

namespace {

// Draws every visible face, far to near, as paint(surface, face) says: a
// colour for the frame image, the surface number for the id image.
template <typename Paint>
void rasterize(cv::Mat& image, const std::vector<Surface>& surfaces, const PinholeCamera& camera, Paint paint) {
  std::vector<size_t> live;  // boxes with some part in front of the camera
  for (size_t i = 0; i < surfaces.size(); ++i) {
    const auto corners = surfaces[i].box.corners();
    if (std::any_of(corners.begin(), corners.end(),
                    [&](const Vec3& c) { return camera.cam_from_world(c).z() > kNear; }))
      live.push_back(i);
  }
  for (size_t s : drawing_order(surfaces, live, camera)) {
    const Surface& surface = surfaces[s];
    const auto corners = surface.box.corners();
    for (int face = 0; face < 6; ++face) {
      const Vec3 normal = face_normal(surface.box, face);
      const Vec3 on_face = surface.box.center + normal * surface.box.half_extents()[face / 2];
      if (normal.dot(camera.center - on_face) <= 0) continue;  // back face
      std::vector<Vec3> polygon;
      for (int id : face_corners(face)) polygon.push_back(camera.cam_from_world(corners[id]));
      polygon = clip_near(polygon);
      if (polygon.size() < 3) continue;
      std::vector<cv::Point> pixels;
      for (const Vec3& p : polygon) {
        const double u = camera.fx * p.x() / p.z() + camera.cx, v = camera.fy * p.y() / p.z() + camera.cy;
        pixels.emplace_back(static_cast<int>(std::lround(u * (1 << kShift))),
                            static_cast<int>(std::lround(v * (1 << kShift))));
      }
      cv::fillConvexPoly(image, pixels, paint(s, face), cv::LINE_8, kShift);
    }
  }
}

}  // namespace

cv::Mat render_frame(const std::vector<Surface>& surfaces, const PinholeCamera& camera) {
  cv::Mat image(camera.height, camera.width, CV_8UC3, cv::Scalar(0, 0, 0));
  rasterize(image, surfaces, camera, [&](size_t s, int face) { return cv::Scalar(face_colour(surfaces[s], face)); });
  return image;
}

cv::Mat render_surface_ids(const std::vector<Surface>& surfaces, const PinholeCamera& camera) {
  cv::Mat ids(camera.height, camera.width, CV_32SC1, cv::Scalar(-1));
  rasterize(ids, surfaces, camera, [](size_t s, int) { return cv::Scalar(static_cast<double>(s)); });
  return ids;
}

std::optional<SurfaceHit> nearest_surface(const std::vector<Surface>& surfaces,
                                          const PinholeCamera& camera, const Vec2& pixel) {
  const Vec3 ray_cam((pixel.x() - camera.cx) / camera.fx, (pixel.y() - camera.cy) / camera.fy, 1.0);
  const Vec3 ray = camera.world_from_cam_rotation * ray_cam.normalized();
  std::optional<SurfaceHit> best;
  for (size_t s = 0; s < surfaces.size(); ++s) {
    const OrientedBox& box = surfaces[s].box;
    const geometry::Mat3 r = box.axes();
    const Vec3 o = r.transpose() * (camera.center - box.center);
    const Vec3 d = r.transpose() * ray;
    const Vec3 h = box.half_extents();
    double t_enter = -std::numeric_limits<double>::infinity(), t_exit = std::numeric_limits<double>::infinity();
    int face = -1;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        miss = std::abs(o[k]) > h[k];
        continue;
      }
      // Entering through the face the ray points into: -h side when d > 0.
      const double t_in = ((d[k] > 0 ? -h[k] : h[k]) - o[k]) / d[k];
      const double t_out = ((d[k] > 0 ? h[k] : -h[k]) - o[k]) / d[k];
      if (t_in > t_enter) {
        t_enter = t_in;
        face = 2 * k + (d[k] > 0 ? 0 : 1);
      }
      t_exit = std::min(t_exit, t_out);
    }
    if (miss || face < 0 || t_enter > t_exit || t_enter <= 0) continue;
    if (!best || t_enter < best->t) best = SurfaceHit{s, face, t_enter};
  }
  return best;
}

}  // namespace graft::scenegen
