// The exact box distance against independent references on thousands of random
// pairs: a brute-force minimisation over every pair of faces of the two boxes
// (an upper bound, since each candidate is a real pair of points, and exact at
// the optimal pair of faces) and a lower bound from the separating axes. The
// exact answer must lie between them and match the brute force.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "geometry/geometry.h"

namespace graft::geometry {
namespace {

// Upper bound by brute force: a point of a box is c + R u with u in the box
// [-h, h]^3, so the squared distance is a convex quadratic in the six box
// coordinates (u, v). Its minimum lies in the relative interior of some face
// of that 6D box: each coordinate at its lower bound, its upper bound, or free.
// Try every such face (3^6 of them) with at most 3 free coordinates (more are
// always rank deficient, and then a lower face holds the minimum too), solve
// the least-squares problem in the free coordinates, clamp to the bounds so
// the pair stays real, and keep the best.
double brute_force_distance(const OrientedBox& a, const OrientedBox& b) {
  const Mat3 ra = a.axes(), rb = b.axes();
  const Vec3 ha = a.half_extents(), hb = b.half_extents();
  Eigen::Matrix<double, 3, 6> directions;
  directions << ra, -rb;  // d(p - q) / d(u, v)
  Eigen::Matrix<double, 6, 1> half;
  half << ha, hb;
  double best = std::numeric_limits<double>::infinity();
  for (int code = 0; code < 729; ++code) {
    int state[6], free_count = 0;
    for (int k = 0, c = code; k < 6; ++k, c /= 3) {
      state[k] = c % 3;  // 0 low, 1 high, 2 free
      free_count += state[k] == 2;
    }
    if (free_count > 3) continue;
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < 6; ++k) {
      if (state[k] != 2) x[k] = state[k] == 0 ? -half[k] : half[k];
    }
    Vec3 residual = a.center - b.center + directions * x;
    if (free_count > 0) {
      // At most 3 x 3, kept on the stack: this runs 729 times per pair.
      Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> jacobian(3, free_count);
      std::vector<int> free_index;
      for (int k = 0; k < 6; ++k) {
        if (state[k] == 2) {
          jacobian.col(static_cast<Eigen::Index>(free_index.size())) = directions.col(k);
          free_index.push_back(k);
        }
      }
      Eigen::ColPivHouseholderQR<decltype(jacobian)> qr(jacobian);
      qr.setThreshold(1e-13);
      if (qr.rank() < free_count) continue;
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> step = qr.solve(-residual);
      for (int i = 0; i < free_count; ++i) {
        const int k = free_index[i];
        x[k] = std::clamp(step[i], -half[k], half[k]);
      }
      residual = a.center - b.center + directions * x;
    }
    best = std::min(best, residual.norm());
  }
  return best;
}

// Lower bound: the largest gap between the boxes' projections onto any of the
// 15 candidate axes, each axis normalised. Every projection gap is at most the
// Euclidean distance.
double separating_axis_lower_bound(const OrientedBox& a, const OrientedBox& b) {
  const Mat3 ra = a.axes(), rb = b.axes();
  std::vector<Vec3> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(ra.col(i));
    axes.push_back(rb.col(i));
    for (int j = 0; j < 3; ++j) axes.push_back(ra.col(i).cross(rb.col(j)));
  }
  const auto ca = a.corners(), cb = b.corners();
  double bound = 0.0;
  for (Vec3 axis : axes) {
    if (axis.norm() < 1e-6) continue;  // parallel edges: covered by the face axes
    axis.normalize();
    double min_a = INFINITY, max_a = -INFINITY, min_b = INFINITY, max_b = -INFINITY;
    for (int k = 0; k < 8; ++k) {
      min_a = std::min(min_a, axis.dot(ca[k]));
      max_a = std::max(max_a, axis.dot(ca[k]));
      min_b = std::min(min_b, axis.dot(cb[k]));
      max_b = std::max(max_b, axis.dot(cb[k]));
    }
    bound = std::max({bound, min_b - max_a, min_a - max_b});
  }
  return bound;
}

struct Stats {
  int pairs = 0, overlapping = 0;
  double worst_difference = 0.0;  // |exact - brute force|
};

// Every property the exact distance must have, for one pair.
void check_pair(const OrientedBox& a, const OrientedBox& b, const std::string& what, Stats& stats) {
  SCOPED_TRACE(what + " pair " + std::to_string(stats.pairs));
  ++stats.pairs;
  const BoxDistance ab = box_distance(a, b);
  const BoxDistance ba = box_distance(b, a);
  const double reference = brute_force_distance(a, b);
  const double lower = separating_axis_lower_bound(a, b);

  ASSERT_TRUE(std::isfinite(ab.distance));
  EXPECT_NEAR(ab.distance, ba.distance, 1e-12 * (1.0 + ab.distance)) << "not symmetric";
  EXPECT_TRUE(a.contains(ab.point_a, 1e-9)) << "point_a is not on box a";
  EXPECT_TRUE(b.contains(ab.point_b, 1e-9)) << "point_b is not on box b";
  EXPECT_NEAR((ab.point_a - ab.point_b).norm(), ab.distance, 1e-12);
  EXPECT_LE(ab.distance, reference + 1e-9) << "exact exceeds the brute force";
  EXPECT_GE(ab.distance, lower - 1e-12) << "exact is below the separating-axis bound";
  EXPECT_NEAR(ab.distance, reference, 1e-9) << "exact misses the brute force";
  EXPECT_EQ(boxes_intersect(a, b), ab.distance == 0.0);
  if (ab.distance == 0.0) {
    ++stats.overlapping;
    EXPECT_TRUE(ab.point_a == ab.point_b);
    EXPECT_TRUE(b.contains(ab.point_a, 1e-9)) << "common point is not in box b";
  }
  stats.worst_difference = std::max(stats.worst_difference, std::abs(reference - ab.distance));
}

void report(const std::string& what, const Stats& stats) {
  std::cout << what << ": " << stats.pairs << " pairs, " << stats.overlapping
            << " at distance 0, worst |exact - brute force| " << stats.worst_difference << "\n";
}

class RandomBoxes {
 public:
  explicit RandomBoxes(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Eigen::Quaterniond rotation() {  // uniform on SO(3): a normalised 4D Gaussian
    std::normal_distribution<double> n(0.0, 1.0);
    return Eigen::Quaterniond(n(rng_), n(rng_), n(rng_), n(rng_)).normalized();
  }
  Vec3 point(double half_range) {
    return {uniform(-half_range, half_range), uniform(-half_range, half_range),
            uniform(-half_range, half_range)};
  }
  OrientedBox box(double center_range, double min_extent, double max_extent) {
    OrientedBox box;
    box.center = point(center_range);
    box.extents = {uniform(min_extent, max_extent), uniform(min_extent, max_extent),
                   uniform(min_extent, max_extent)};
    box.world_from_box = rotation();
    return box;
  }

 private:
  std::mt19937_64 rng_;
};

TEST(BoxDistanceRandom, RotatedPairsAtAnySeparation) {
  RandomBoxes random(1);
  Stats stats;
  for (int i = 0; i < 3000; ++i) {
    const OrientedBox a = random.box(0.0, 0.05, 2.0);
    const OrientedBox b = random.box(2.5, 0.05, 2.0);
    check_pair(a, b, "rotated", stats);
  }
  EXPECT_GT(stats.overlapping, 100);  // both regimes are exercised
  EXPECT_LT(stats.overlapping, stats.pairs - 1000);
  report("rotated", stats);
}

TEST(BoxDistanceRandom, ThinAndFlatBoxes) {
  RandomBoxes random(2);
  Stats stats;
  for (int i = 0; i < 2000; ++i) {
    OrientedBox a = random.box(0.0, 0.05, 2.0);
    OrientedBox b = random.box(2.0, 0.05, 2.0);
    a.extents[i % 3] = random.uniform(1e-4, 1e-2);  // a sheet (a picture, a door leaf)
    b.extents[(i / 3) % 3] = random.uniform(1e-4, 1e-2);
    if (i % 2) b.extents[(i / 3 + 1) % 3] = random.uniform(1e-4, 1e-2);  // a rod
    check_pair(a, b, "thin", stats);
  }
  report("thin", stats);
}

TEST(BoxDistanceRandom, ParallelEdgesAndSharedOrientations) {
  // Equal or axis-permuted rotations make every cross-product axis degenerate.
  RandomBoxes random(3);
  Stats stats;
  for (int i = 0; i < 2000; ++i) {
    OrientedBox a = random.box(0.0, 0.1, 2.0);
    OrientedBox b = random.box(2.0, 0.1, 2.0);
    if (i % 3 == 0) a.world_from_box = b.world_from_box = Eigen::Quaterniond::Identity();
    if (i % 3 == 1) b.world_from_box = a.world_from_box;
    if (i % 3 == 2) b.world_from_box = a.world_from_box * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ());
    check_pair(a, b, "parallel", stats);
  }
  report("parallel", stats);
}

TEST(BoxDistanceRandom, TouchingPairsAreAtZero) {
  // Move b by its closest-point gap so that it touches a; then the distance is
  // zero up to rounding, and a tiny bit further apart it is positive again.
  RandomBoxes random(4);
  Stats stats;
  int touching = 0;
  for (int i = 0; i < 1000; ++i) {
    const OrientedBox a = random.box(0.0, 0.1, 2.0);
    OrientedBox b = random.box(3.0, 0.1, 2.0);
    const BoxDistance apart = box_distance(a, b);
    if (apart.distance == 0.0) continue;
    const Vec3 gap = apart.point_b - apart.point_a;
    b.center -= gap;
    const BoxDistance touch = box_distance(a, b);
    EXPECT_LE(touch.distance, 1e-12);
    check_pair(a, b, "touching", stats);
    ++touching;
    OrientedBox nudged = b;
    nudged.center += 1e-6 * gap.normalized();
    EXPECT_NEAR(box_distance(a, nudged).distance, 1e-6, 1e-11);
    check_pair(a, nudged, "nudged", stats);
  }
  report("touching and nudged", stats);
  EXPECT_GT(touching, 900);
}

TEST(BoxDistanceRandom, FaceToFaceContactOfAlignedBoxes) {
  RandomBoxes random(5);
  Stats stats;
  for (int i = 0; i < 500; ++i) {
    OrientedBox a = random.box(0.0, 0.1, 2.0);
    OrientedBox b = a;
    b.extents = {random.uniform(0.1, 2.0), random.uniform(0.1, 2.0), random.uniform(0.1, 2.0)};
    const int axis = i % 3;
    // b sits on a's face along `axis`, slid sideways but still overlapping in face area.
    Vec3 offset_local = Vec3::Zero();
    offset_local[axis] = 0.5 * (a.extents[axis] + b.extents[axis]);
    offset_local[(axis + 1) % 3] = random.uniform(-0.2, 0.2) * a.extents[(axis + 1) % 3];
    b.center = a.center + a.axes() * offset_local;
    EXPECT_LE(box_distance(a, b).distance, 1e-12);
    check_pair(a, b, "face contact", stats);
  }
  report("face contact", stats);
}

TEST(BoxDistanceRandom, OverlappingAndNestedPairsAreZero) {
  RandomBoxes random(6);
  Stats stats;
  for (int i = 0; i < 1000; ++i) {
    const OrientedBox a = random.box(0.0, 0.5, 2.0);
    OrientedBox b = random.box(0.0, 0.05, 2.0);
    if (i % 2) {  // nested: a small box strictly inside a
      const Vec3 local = a.half_extents().cwiseProduct(random.point(0.5));
      b.center = a.center + a.axes() * local;
      b.extents = 0.2 * a.extents.minCoeff() * Vec3(random.uniform(0.1, 1), random.uniform(0.1, 1),
                                                   random.uniform(0.1, 1));
    } else {  // centres closer than the smallest half extent: they overlap
      b.center = a.center + random.point(0.2) * std::min(a.extents.minCoeff(), b.extents.minCoeff());
    }
    const BoxDistance d = box_distance(a, b);
    EXPECT_EQ(d.distance, 0.0);
    check_pair(a, b, i % 2 ? "nested" : "overlapping", stats);
  }
  report("overlapping and nested", stats);
  EXPECT_EQ(stats.overlapping, stats.pairs);
}

TEST(BoxDistanceRandom, NearlyTouchingGaps) {
  // Gaps from a micrometre to a millimetre along a random closest direction.
  RandomBoxes random(7);
  Stats stats;
  for (int i = 0; i < 1000; ++i) {
    const OrientedBox a = random.box(0.0, 0.1, 2.0);
    OrientedBox b = random.box(3.0, 0.1, 2.0);
    const BoxDistance apart = box_distance(a, b);
    if (apart.distance == 0.0) continue;
    const double wanted = std::pow(10.0, random.uniform(-6, -3));
    b.center -= (apart.point_b - apart.point_a) * (1.0 - wanted / apart.distance);
    EXPECT_NEAR(box_distance(a, b).distance, wanted, 1e-12);
    check_pair(a, b, "near", stats);
  }
  report("near", stats);
}

}  // namespace
}  // namespace graft::geometry
