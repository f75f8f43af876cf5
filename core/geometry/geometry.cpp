#include "geometry/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graft::geometry {
namespace {

// Corner i takes +half on axis k when bit k of i is set, -half otherwise.
std::array<Vec3, 8> corners_of(const Vec3& center, const Mat3& axes, const Vec3& half) {
  std::array<Vec3, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Vec3 sign((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    out[i] = center + axes * sign.cwiseProduct(half);
  }
  return out;
}

// The point of the solid box (center, axes as columns, half extents) nearest
// to p: clamped in box coordinates.
Vec3 clamp_to_box(const Vec3& center, const Mat3& axes, const Vec3& half, const Vec3& p) {
  const Vec3 local = axes.transpose() * (p - center);
  return center + axes * local.cwiseMax(-half).cwiseMin(half);
}

// A box prepared for repeated queries: axes as rows so that a world offset maps
// to box coordinates with one product, and its corners in world coordinates.
struct PreparedBox {
  Vec3 center;
  Mat3 axes;       // columns = box axes in world
  Mat3 box_from_world;  // axes transposed
  Vec3 half;
  std::array<Vec3, 8> corners;

  explicit PreparedBox(const OrientedBox& box)
      : center(box.center),
        axes(box.axes()),
        box_from_world(axes.transpose()),
        half(box.half_extents()),
        corners(corners_of(center, axes, half)) {}

  // Clips the segment [p0,p1] to the solid box (slab method in box
  // coordinates). Returns a point of the clipped piece, the middle of it so
  // that it sits inside the box as far as rounding allows.
  std::optional<Vec3> segment_point_inside(const Vec3& p0, const Vec3& p1) const {
    const Vec3 origin = box_from_world * (p0 - center);
    const Vec3 direction = box_from_world * (p1 - p0);
    double s_min = 0.0, s_max = 1.0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(direction[k]) < 1e-300) {
        if (std::abs(origin[k]) > half[k]) return std::nullopt;
        continue;
      }
      double s_enter = (-half[k] - origin[k]) / direction[k];
      double s_leave = (half[k] - origin[k]) / direction[k];
      if (s_enter > s_leave) std::swap(s_enter, s_leave);
      s_min = std::max(s_min, s_enter);
      s_max = std::min(s_max, s_leave);
      if (s_min > s_max) return std::nullopt;
    }
    return p0 + 0.5 * (s_min + s_max) * (p1 - p0);
  }
};

// Edge e (0..11) of a box joins corners kEdges[e][0] and kEdges[e][1]; it runs
// along axis e / 4 and the two other corner bits say which faces it borders.
constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7},   // along axis 0
                               {0, 2}, {1, 3}, {4, 6}, {5, 7},   // along axis 1
                               {0, 4}, {1, 5}, {2, 6}, {3, 7}};  // along axis 2

// Faces of `box` that the other box reaches beyond: bit (2k + (sign > 0)) set
// when the other box has points strictly outside the plane of face (k, sign).
// `offset` is the other centre in this box's coordinates and `reach[k]` the
// other box's support radius along this box's axis k.
unsigned outward_faces(const Vec3& half, const Vec3& offset, const Vec3& reach) {
  unsigned faces = 0;
  for (int k = 0; k < 3; ++k) {
    // A small slack keeps borderline faces: an extra candidate is harmless,
    // a missing one could lose the true closest pair.
    const double slack = 1e-9 * (half[k] + reach[k] + std::abs(offset[k]));
    if (offset[k] + reach[k] > half[k] - slack) faces |= 1u << (2 * k + 1);
    if (-offset[k] + reach[k] > half[k] - slack) faces |= 1u << (2 * k);
  }
  return faces;
}

// A corner touches face (k, sign) when its bit k matches the sign.
bool corner_on_faces(int corner, unsigned faces) {
  for (int k = 0; k < 3; ++k) {
    const int side = (corner >> k) & 1;
    if (faces & (1u << (2 * k + side))) return true;
  }
  return false;
}

// An edge along axis k borders the faces of the two other axes that its
// corners share.
bool edge_on_faces(int edge, unsigned faces) {
  const int along = edge / 4;
  const int corner = kEdges[edge][0];
  for (int k = 0; k < 3; ++k) {
    if (k == along) continue;
    const int side = (corner >> k) & 1;
    if (faces & (1u << (2 * k + side))) return true;
  }
  return false;
}

// A lower bound on the squared distance from a segment to a box, the segment
// given by its ends in the box's coordinates: along each box axis, every point
// of the segment is at least as far from the slab as the segment's span is.
double segment_to_box_bound(const Vec3& p, const Vec3& q, const Vec3& half) {
  double bound = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({0.0, std::min(p[k], q[k]) - half[k], -half[k] - std::max(p[k], q[k])});
    bound += gap * gap;
  }
  return bound;
}

struct Candidate {
  double squared = std::numeric_limits<double>::infinity();
  Vec3 point_a = Vec3::Zero(), point_b = Vec3::Zero();
  void offer(const Vec3& pa, const Vec3& pb) {
    const double d2 = (pa - pb).squaredNorm();
    if (d2 < squared) {
      squared = d2;
      point_a = pa;
      point_b = pb;
    }
  }
};

// The closest pair of two disjoint boxes, searched over the feature pairs that
// can hold it. Why this set is exhaustive: let p in A and q in B be a closest
// pair, each in the relative interior of a face of its box (vertex, edge or
// facet; dimensions da, db). Optimality makes q - p orthogonal to both faces,
// so both faces' direction spaces lie in the 2D plane orthogonal to q - p. If
// da + db >= 3 those spaces share a direction v; sliding p and q together
// along v keeps q - p, hence the distance, until one of them reaches the
// boundary of its face, a face of lower dimension. Repeating ends with
// da + db <= 2: a vertex of one box against the other box (covered exactly by
// the nearest point of the other solid box to each corner) or an edge against
// an edge (covered by the segment pairs). Every candidate is a real pair of
// points of the boxes, so the minimum over them is the distance.
// Pruning: q - p lies in A's normal cone at p, spanned by the normals of the
// faces meeting at p, and for at least one of them q is strictly beyond its
// plane; so p's feature borders a face of A that B reaches beyond
// (outward_faces), and likewise for q. Features bordering no such face are
// skipped, and so are edge pairs that a lower bound shows cannot beat the best.
Candidate closest_features(const PreparedBox& a, const PreparedBox& b, const Mat3& abs_a_from_b) {
  const Vec3 b_in_a = a.box_from_world * (b.center - a.center);
  const Vec3 a_in_b = b.box_from_world * (a.center - b.center);
  const unsigned faces_a = outward_faces(a.half, b_in_a, abs_a_from_b * b.half);
  const unsigned faces_b = outward_faces(b.half, a_in_b, abs_a_from_b.transpose() * a.half);

  // Each box's corners in the other's coordinates, where a corner's distance
  // to the box is a clamp.
  std::array<Vec3, 8> a_corners_in_b, b_corners_in_a;
  for (int i = 0; i < 8; ++i) {
    a_corners_in_b[i] = b.box_from_world * (a.corners[i] - b.center);
    b_corners_in_a[i] = a.box_from_world * (b.corners[i] - a.center);
  }
  Candidate best;
  auto corner_to_box = [&best](const Vec3& local, const PreparedBox& box, const Vec3& corner,
                               bool corner_of_a) {
    const Vec3 clamped = local.cwiseMax(-box.half).cwiseMin(box.half);
    const double d2 = (local - clamped).squaredNorm();
    if (d2 >= best.squared) return;
    const Vec3 on_box = box.center + box.axes * clamped;
    best.squared = d2;
    best.point_a = corner_of_a ? corner : on_box;
    best.point_b = corner_of_a ? on_box : corner;
  };
  for (int i = 0; i < 8; ++i) {
    if (corner_on_faces(i, faces_a)) corner_to_box(a_corners_in_b[i], b, a.corners[i], true);
    if (corner_on_faces(i, faces_b)) corner_to_box(b_corners_in_a[i], a, b.corners[i], false);
  }

  // The corners usually settle it; an edge pair is computed only when neither
  // edge is provably farther from the other box than the best pair so far.
  std::array<double, 12> bound_a, bound_b;
  for (int e = 0; e < 12; ++e) {
    bound_a[e] = edge_on_faces(e, faces_a)
                     ? segment_to_box_bound(a_corners_in_b[kEdges[e][0]], a_corners_in_b[kEdges[e][1]], b.half)
                     : std::numeric_limits<double>::infinity();
    bound_b[e] = edge_on_faces(e, faces_b)
                     ? segment_to_box_bound(b_corners_in_a[kEdges[e][0]], b_corners_in_a[kEdges[e][1]], a.half)
                     : std::numeric_limits<double>::infinity();
  }
  for (int ea = 0; ea < 12; ++ea) {
    for (int eb = 0; eb < 12; ++eb) {
      if (bound_a[ea] >= best.squared) break;
      if (bound_b[eb] >= best.squared) continue;
      const auto [pa, pb] =
          closest_points_on_segments(a.corners[kEdges[ea][0]], a.corners[kEdges[ea][1]],
                                     b.corners[kEdges[eb][0]], b.corners[kEdges[eb][1]]);
      best.offer(pa, pb);
    }
  }
  return best;
}

// Separating axis test over the 15 axes (3 + 3 face normals, 9 edge cross
// products), in a's coordinates. `abs_a_from_b` gets |R| plus a small epsilon:
// for (nearly) parallel edges the cross product is (nearly) zero and both sides
// of the test vanish into rounding; the epsilon makes those axes never claim a
// separation that the face axes would not also find.
bool separated(const PreparedBox& a, const PreparedBox& b, const Mat3& a_from_b, Mat3& abs_a_from_b) {
  const Vec3 t = a.box_from_world * (b.center - a.center);
  const double epsilon = 1e-12;
  abs_a_from_b = a_from_b.cwiseAbs().array() + epsilon;
  const Vec3& ha = a.half;
  const Vec3& hb = b.half;
  const Mat3& R = a_from_b;
  const Mat3& AR = abs_a_from_b;
  for (int i = 0; i < 3; ++i) {  // a's face normals
    if (std::abs(t[i]) > ha[i] + AR.row(i).dot(hb)) return true;
  }
  for (int j = 0; j < 3; ++j) {  // b's face normals
    if (std::abs(R.col(j).dot(t)) > AR.col(j).dot(ha) + hb[j]) return true;
  }
  for (int i = 0; i < 3; ++i) {  // a_i x b_j
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * AR(i2, j) + ha[i2] * AR(i1, j);
      const double rb = hb[j1] * AR(i, j2) + hb[j2] * AR(i, j1);
      const double gap = t[i2] * R(i1, j) - t[i1] * R(i2, j);
      if (std::abs(gap) > ra + rb) return true;
    }
  }
  return false;
}

// A point common to two boxes the SAT did not separate. Every vertex of the
// (non-empty, convex) intersection is cut by three face planes: three of one
// box (a corner of it inside the other) or two of one and one of the other (a
// point of an edge inside the other box). Both lie on an edge of one box that
// passes through the other, so clipping the 24 edges finds a common point
// whenever one exists.
std::optional<Vec3> common_point(const PreparedBox& a, const PreparedBox& b) {
  for (int e = 0; e < 12; ++e) {
    if (auto p = b.segment_point_inside(a.corners[kEdges[e][0]], a.corners[kEdges[e][1]])) return p;
    if (auto p = a.segment_point_inside(b.corners[kEdges[e][0]], b.corners[kEdges[e][1]])) return p;
  }
  return std::nullopt;
}

}  // namespace

std::array<Vec3, 8> OrientedBox::corners() const {
  return corners_of(center, axes(), half_extents());
}

Vec3 OrientedBox::closest_point(const Vec3& p) const {
  return clamp_to_box(center, axes(), half_extents(), p);
}

bool OrientedBox::contains(const Vec3& p, double tolerance) const {
  const Vec3 local = axes().transpose() * (p - center);
  const Vec3 h = half_extents();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(local[k]) > h[k] + tolerance) return false;
  }
  return true;
}

bool boxes_intersect(const OrientedBox& a, const OrientedBox& b) {
  // Defined through box_distance so the two never disagree on a touching pair:
  // the SAT settles almost every pair, the clip and the features the rest.
  return box_distance(a, b).distance == 0.0;
}

BoxDistance box_distance(const OrientedBox& a, const OrientedBox& b) {
  const PreparedBox pa(a), pb(b);
  const Mat3 a_from_b = pa.box_from_world * pb.axes;
  Mat3 abs_a_from_b;
  if (!separated(pa, pb, a_from_b, abs_a_from_b)) {
    if (auto p = common_point(pa, pb)) return {0.0, *p, *p};
    // Not separated by the conservative SAT yet disjoint: a gap at rounding level.
  }
  const Candidate best = closest_features(pa, pb, abs_a_from_b);
  // Corner candidates were compared in box coordinates; report the distance
  // of the world points themselves so the two always agree.
  return {(best.point_a - best.point_b).norm(), best.point_a, best.point_b};
}

std::pair<Vec3, Vec3> closest_points_on_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                                 const Vec3& q1) {
  // Minimise |p0 + s u - (q0 + t v)|^2 over s, t in [0, 1]: the closest
  // parameters of the two lines, s clamped; then the best t for that s, and if
  // t had to be clamped, the best s for that t.
  const Vec3 u = p1 - p0, v = q1 - q0, w = p0 - q0;
  const double uu = u.squaredNorm(), vv = v.squaredNorm(), uv = u.dot(v);
  const double uw = u.dot(w), vw = v.dot(w);
  const double tiny = 1e-300;
  if (uu <= tiny && vv <= tiny) return {p0, q0};
  double s = 0.0, t = 0.0;
  if (uu <= tiny) {
    t = std::clamp(vw / vv, 0.0, 1.0);
  } else if (vv <= tiny) {
    s = std::clamp(-uw / uu, 0.0, 1.0);
  } else {
    // Cross products instead of uu*vv - uv^2: no cancellation for nearly
    // parallel segments. Truly parallel ones: any s works after the clamps.
    const Vec3 n = u.cross(v);
    const double nn = n.squaredNorm();
    if (nn > 1e-24 * uu * vv) s = std::clamp((-w).cross(v).dot(n) / nn, 0.0, 1.0);
    t = (uv * s + vw) / vv;
    if (t < 0.0 || t > 1.0) {
      t = std::clamp(t, 0.0, 1.0);
      s = std::clamp((uv * t - uw) / uu, 0.0, 1.0);
    }
  }
  return {p0 + s * u, q0 + t * v};
}

std::vector<Vec2> footprint(const OrientedBox& box) {
  std::vector<Vec2> points;
  points.reserve(8);
  for (const Vec3& c : box.corners()) points.emplace_back(c.x(), c.y());
  return convex_hull(std::move(points));
}

std::vector<Vec2> convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2& p, const Vec2& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;

  // Monotone chain. Turns within rounding of straight count as collinear and
  // are dropped, so near-duplicate corners (a box tilted by a hair) vanish.
  double scale = 0.0;
  for (const Vec2& p : points) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  scale = std::max(scale, points.back().x() - points.front().x());
  const double straight = 1e-12 * scale * scale;
  auto turns_left = [straight](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x()) > straight;
  };
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && !turns_left(hull[k - 2], hull[k - 1], points[i])) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && !turns_left(hull[k - 2], hull[k - 1], points[i])) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

double polygon_area(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2& p = polygon[i];
    const Vec2& q = polygon[(i + 1) % n];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(twice);
}

std::optional<Vec2> PinholeCamera::project(const Vec3& x_world) const {
  return project_cam(cam_from_world(x_world));
}

bool is_rotation(const Mat3& m, double tolerance) {
  if (!m.allFinite()) return false;
  const double orthonormal_error = (m.transpose() * m - Mat3::Identity()).cwiseAbs().maxCoeff();
  return orthonormal_error <= tolerance && std::abs(m.determinant() - 1.0) <= tolerance;
}

}  // namespace graft::geometry
