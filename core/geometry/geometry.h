// Boxes, exact box-to-box distance, floor-plane footprints and pinhole projection.
// Conventions: metres, world z up (the floor is the xy plane), rotations named
// by their frames (world_from_box maps box coordinates to world coordinates).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

namespace graft::geometry {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// An oriented box: centre (world), full extents along its own axes, and the
// world_from_box rotation whose columns are the box axes in world coordinates.
struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Vec3 extents = Vec3::Zero();
  Eigen::Quaterniond world_from_box = Eigen::Quaterniond::Identity();

  Mat3 axes() const { return world_from_box.toRotationMatrix(); }
  Vec3 half_extents() const { return 0.5 * extents; }
  // The 8 corners: centre offset by +-half extents along each axis. Corner i
  // takes the sign (bit k of i set -> +) on axis k.
  std::array<Vec3, 8> corners() const;
  // The closest point of the (solid) box to p; p itself when p is inside.
  Vec3 closest_point(const Vec3& p) const;
  bool contains(const Vec3& p, double tolerance = 1e-12) const;
};

// Result of the exact distance between two solid oriented boxes.
struct BoxDistance {
  double distance = 0.0;  // 0 when the boxes touch or overlap
  Vec3 point_a = Vec3::Zero();  // closest point on/in box a
  Vec3 point_b = Vec3::Zero();  // closest point on/in box b
};

// True when the two solid boxes share at least one point (separating axis test).
bool boxes_intersect(const OrientedBox& a, const OrientedBox& b);

// Exact Euclidean distance between two solid oriented boxes, with a pair of
// closest points. Not sampled and not axis-aligned.
BoxDistance box_distance(const OrientedBox& a, const OrientedBox& b);

// The closest points of two segments [p0,p1] and [q0,q1].
std::pair<Vec3, Vec3> closest_points_on_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                                 const Vec3& q1);

// The box's exact footprint on the floor plane (xy): the convex hull of its
// corners' projections, counter-clockwise.
std::vector<Vec2> footprint(const OrientedBox& box);

// Convex hull of 2D points, counter-clockwise, without collinear points.
std::vector<Vec2> convex_hull(std::vector<Vec2> points);

// Area of a simple polygon (absolute value, shoelace formula).
double polygon_area(const std::vector<Vec2>& polygon);

// A pinhole camera (OpenCV: x right, y down, z forward) with its world pose.
struct PinholeCamera {
  Mat3 world_from_cam_rotation = Mat3::Identity();
  Vec3 center = Vec3::Zero();  // camera centre in world
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;

  Vec3 optical_axis() const { return world_from_cam_rotation.col(2); }
  Vec3 cam_from_world(const Vec3& x_world) const {
    return world_from_cam_rotation.transpose() * (x_world - center);
  }
  // Pixel of a world point, or nothing when it is not in front of the camera.
  std::optional<Vec2> project(const Vec3& x_world) const;
  // The same for a point already in camera coordinates (inline: hot loops
  // such as frame ranking project many camera-space points).
  std::optional<Vec2> project_cam(const Vec3& x_cam) const {
    if (!(x_cam.z() > 0.0)) return std::nullopt;  // behind, on the camera plane, or NaN
    const double inv_z = 1.0 / x_cam.z();           // one division, not two
    return Vec2(fx * x_cam.x() * inv_z + cx, fy * x_cam.y() * inv_z + cy);
  }
  bool in_image(const Vec2& pixel) const {
    return pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < width && pixel.y() < height;
  }
  // project_cam(x_cam) exists and is in_image, tested without dividing by
  // depth (pixel bounds times z), for loops that only count such points.
  // Equal to the two-step test except possibly for rounding on the boundary.
  bool in_image_cam(const Vec3& x_cam) const {
    const double z = x_cam.z();
    if (!(z > 0.0)) return false;
    const double u = fx * x_cam.x() + cx * z, v = fy * x_cam.y() + cy * z;  // pixel * z
    return u >= 0 && v >= 0 && u < width * z && v < height * z;
  }
};

// True when m is a rotation: orthonormal columns and determinant +1, within tol.
bool is_rotation(const Mat3& m, double tolerance = 1e-6);

}  // namespace graft::geometry
