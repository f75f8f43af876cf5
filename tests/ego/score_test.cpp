// Eq. (1)-(5) against values computed by hand for a known camera and box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ego/ego.h"
#include "wire/wire.h"

namespace {

using graft::ego::Params;
using graft::ego::score_view;
using graft::geometry::OrientedBox;
using graft::geometry::PinholeCamera;
using graft::geometry::Vec3;

// At the origin looking along world +z; 100x80 image, rho = sqrt(50^2 + 40^2).
PinholeCamera test_camera(double f = 100) {
  PinholeCamera c;
  c.fx = c.fy = f;
  c.cx = 50;
  c.cy = 40;
  c.width = 100;
  c.height = 80;
  return c;
}

OrientedBox cube(const Vec3& center, double size) {
  OrientedBox b;
  b.center = center;
  b.extents = Vec3::Constant(size);
  return b;
}

const double kRho = std::sqrt(50.0 * 50 + 40 * 40);

TEST(EgoScore, CentredCubeAtTwoMetres) {
  const auto v = score_view(cube({0, 0, 2}, 0.4), test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 8);
  EXPECT_DOUBLE_EQ(v.distance, 2.0);
  EXPECT_DOUBLE_EQ(v.cos_angle, 1.0);
  EXPECT_TRUE(v.visible);
  ASSERT_TRUE(v.anchor_pixel);
  EXPECT_TRUE(v.anchor_is_center);
  EXPECT_NEAR(v.anchor_pixel->x(), 50, 1e-12);
  EXPECT_NEAR(v.anchor_pixel->y(), 40, 1e-12);
  EXPECT_DOUBLE_EQ(v.proximity, 0.5);
  EXPECT_DOUBLE_EQ(v.centrality, 1.0);
  EXPECT_DOUBLE_EQ(v.coverage, 1.0);
  EXPECT_DOUBLE_EQ(v.score, 0.5);
}

TEST(EgoScore, OffCentreCubeTermsByHand) {
  // Centre projects to (50 + 100*0.5/2, 40 + 100*0.3/2) = (75, 55).
  const auto v = score_view(cube({0.5, 0.3, 2}, 0.4), test_camera(), Params());
  const double d = std::sqrt(0.25 + 0.09 + 4.0);
  EXPECT_EQ(v.corners_in_image, 8);  // farthest corner: u = 50 + 70/1.8 = 88.9, v = 40 + 50/1.8 = 67.8
  EXPECT_NEAR(v.distance, d, 1e-12);
  EXPECT_NEAR(v.cos_angle, 2.0 / d, 1e-12);
  EXPECT_NEAR(v.proximity, 1.0 / d, 1e-12);
  EXPECT_NEAR(v.centrality, 1.0 - std::hypot(25.0, 15.0) / kRho, 1e-12);
  EXPECT_DOUBLE_EQ(v.coverage, 1.0);
  EXPECT_NEAR(v.score, v.proximity * v.centrality * v.coverage, 1e-15);
  EXPECT_NEAR(v.score, (1.0 / d) * (1.0 - std::hypot(25.0, 15.0) / kRho), 1e-12);
}

TEST(EgoScore, ProximityIsFlooredAtOneMetre) {
  const auto v = score_view(cube({0, 0, 0.8}, 0.1), test_camera(), Params());
  EXPECT_TRUE(v.visible);
  EXPECT_DOUBLE_EQ(v.proximity, 1.0);  // 1 / max(0.8, 1)
}

TEST(EgoScore, CentreOutsideImageUsesCentroidOfInImageCorners) {
  // A bar from x = 0.2 to 1.8 at depth 2: its centre projects to u = 100 (outside,
  // the image is [0, 100)); only the four x = 0.2 corners are inside.
  OrientedBox bar;
  bar.center = {1.0, 0, 2};
  bar.extents = {1.6, 0.2, 0.2};
  const auto v = score_view(bar, test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 4);
  ASSERT_TRUE(v.anchor_pixel);
  EXPECT_FALSE(v.anchor_is_center);
  const double u = 50 + 0.5 * (20 / 1.9 + 20 / 2.1);  // mean of the corners' u
  EXPECT_NEAR(v.anchor_pixel->x(), u, 1e-12);
  EXPECT_NEAR(v.anchor_pixel->y(), 40, 1e-12);  // the +-y corners cancel
  EXPECT_NEAR(v.centrality, 1.0 - (u - 50) / kRho, 1e-12);
  EXPECT_DOUBLE_EQ(v.coverage, 0.5);
  EXPECT_NEAR(v.cos_angle, 2.0 / std::sqrt(5.0), 1e-12);
  EXPECT_TRUE(v.visible);
  EXPECT_NEAR(v.score, (1 / std::sqrt(5.0)) * v.centrality * 0.5, 1e-12);
}

TEST(EgoScore, CornersBehindTheCameraDoNotCount) {
  // Straddles the camera plane: the four z = -0.5 corners are behind.
  OrientedBox slab;
  slab.center = {0, 0, 0.5};
  slab.extents = {0.2, 0.2, 2.0};
  const auto v = score_view(slab, test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 4);
}

TEST(EgoScore, CentroidOfTwoCornersWhenTheCentreIsFarOutside) {
  // x in [-2.05, -0.15], y in [-1.7, -0.1], z in [0.9, 1.1]: only the two
  // corners at (-0.15, -0.1, z) project inside; the centre lands at u = -60.
  OrientedBox b;
  b.center = {-1.1, -0.9, 1.0};
  b.extents = {1.9, 1.6, 0.2};
  const auto v = score_view(b, test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 2);
  ASSERT_TRUE(v.anchor_pixel);
  EXPECT_FALSE(v.anchor_is_center);
  const double u = 50 - 0.5 * (15 / 0.9 + 15 / 1.1), w = 40 - 0.5 * (10 / 0.9 + 10 / 1.1);
  EXPECT_NEAR(v.anchor_pixel->x(), u, 1e-12);
  EXPECT_NEAR(v.anchor_pixel->y(), w, 1e-12);
  EXPECT_NEAR(v.centrality, 1.0 - std::hypot(u - 50, w - 40) / kRho, 1e-12);
  EXPECT_DOUBLE_EQ(v.coverage, 0.25);
  // The centre direction is 55 degrees off axis: cos = 1 / |(-1.1, -0.9, 1)|.
  const double d = std::sqrt(1.21 + 0.81 + 1.0);
  EXPECT_NEAR(v.cos_angle, 1.0 / d, 1e-12);
  EXPECT_TRUE(v.visible);
  EXPECT_NEAR(v.score, (1 / d) * v.centrality * 0.25, 1e-12);
}

// Each gate condition alone switches a visible frame off; the others still pass.
TEST(EgoGate, TooFewCornersInImageAlone) {
  const auto v = score_view(cube({0, 0, 2}, 3.0), test_camera(), Params());  // corners at u = 50 +- 83
  EXPECT_EQ(v.corners_in_image, 0);
  EXPECT_FALSE(v.corners_pass);
  EXPECT_TRUE(v.depth_pass);
  EXPECT_TRUE(v.angle_pass);
  EXPECT_FALSE(v.visible);
  EXPECT_EQ(v.score, 0.0);
  EXPECT_DOUBLE_EQ(v.centrality, 1.0);  // the other terms are still reported
}

TEST(EgoGate, MinCornersThresholdIsInclusive) {
  OrientedBox bar;  // exactly 4 corners inside (see the centroid test)
  bar.center = {1.0, 0, 2};
  bar.extents = {1.6, 0.2, 0.2};
  Params p;
  p.min_corners = 4;
  EXPECT_TRUE(score_view(bar, test_camera(), p).visible);
  p.min_corners = 5;
  const auto v = score_view(bar, test_camera(), p);
  EXPECT_FALSE(v.visible);
  EXPECT_FALSE(v.corners_pass);
  EXPECT_TRUE(v.depth_pass && v.angle_pass);
}

TEST(EgoGate, BeyondMaxDepthAlone) {
  const auto v = score_view(cube({0, 0, 4.2}, 0.4), test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 8);
  EXPECT_TRUE(v.corners_pass && v.angle_pass);
  EXPECT_FALSE(v.depth_pass);
  EXPECT_FALSE(v.visible);
  EXPECT_EQ(v.score, 0.0);
  EXPECT_TRUE(score_view(cube({0, 0, 4.0}, 0.4), test_camera(), Params()).visible);  // band is closed
}

TEST(EgoGate, NearerThanMinDepthAlone) {
  const auto v = score_view(cube({0, 0, 0.45}, 0.04), test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 8);
  EXPECT_TRUE(v.corners_pass && v.angle_pass);
  EXPECT_FALSE(v.depth_pass);
  EXPECT_FALSE(v.visible);
  EXPECT_TRUE(score_view(cube({0, 0, 0.5}, 0.04), test_camera(), Params()).visible);
}

TEST(EgoGate, ViewingAngleAlone) {
  // A wide lens (half field of view 68 degrees) sees an object 63 degrees off axis.
  const double a = 63.0 * M_PI / 180;
  const Vec3 c(3 * std::sin(a), 0, 3 * std::cos(a));
  const auto v = score_view(cube(c, 0.1), test_camera(20), Params());
  EXPECT_EQ(v.corners_in_image, 8);
  EXPECT_TRUE(v.corners_pass && v.depth_pass);
  EXPECT_NEAR(v.cos_angle, std::cos(a), 1e-12);
  EXPECT_FALSE(v.angle_pass);
  EXPECT_FALSE(v.visible);
  const double b = 59.0 * M_PI / 180;  // inside tau = 60 degrees
  EXPECT_TRUE(score_view(cube({3 * std::sin(b), 0, 3 * std::cos(b)}, 0.1), test_camera(20), Params()).visible);
}

TEST(EgoGate, ObjectBehindTheCamera) {
  const auto v = score_view(cube({0, 0, -2}, 0.4), test_camera(), Params());
  EXPECT_EQ(v.corners_in_image, 0);
  EXPECT_DOUBLE_EQ(v.cos_angle, -1.0);
  EXPECT_FALSE(v.anchor_pixel);
  EXPECT_FALSE(v.visible);
}

TEST(EgoGate, RotatedCameraFollowsWorldFromCam) {
  // Camera at (0, -3, 1) looking along world +y (OpenCV: x right = world +x,
  // y down = world -z, z forward = world +y).
  PinholeCamera c = test_camera();
  c.center = {0, -3, 1};
  c.world_from_cam_rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const auto v = score_view(cube({0, 0, 1}, 0.4), c, Params());
  EXPECT_TRUE(v.visible);
  EXPECT_DOUBLE_EQ(v.distance, 3.0);
  EXPECT_NEAR(v.cos_angle, 1.0, 1e-12);
  EXPECT_NEAR(v.centrality, 1.0, 1e-12);
  EXPECT_NEAR(v.score, 1.0 / 3.0, 1e-12);
}

TEST(EgoParams, DefaultsAreTableA1) {
  const Params p;
  EXPECT_EQ(p.d_min, 0.5);
  EXPECT_EQ(p.d_max, 4.0);
  EXPECT_EQ(p.cos_tau, 0.5);
  EXPECT_EQ(p.min_corners, 2);
  EXPECT_EQ(p.dedup_window, 15);
  EXPECT_EQ(p.visibility_threshold, 0.0);
  EXPECT_EQ(p.k, 2);
}

TEST(EgoParams, OverridesReplaceOnlyTheGivenKeys) {
  const nlohmann::json overrides = {{"d_max", 6.0}, {"k", 5}};
  const Params p = graft::wire::read_ego_params(graft::json_input::Reader(overrides, "/params"), Params());
  EXPECT_EQ(p.d_max, 6.0);
  EXPECT_EQ(p.k, 5);
  EXPECT_EQ(p.d_min, 0.5);
  const nlohmann::json none = nullptr;  // null means absent
  EXPECT_EQ(graft::wire::read_ego_params(graft::json_input::Reader(none), p).d_max, 6.0);
  const nlohmann::json null_member = {{"d_max", nullptr}};
  EXPECT_EQ(graft::wire::read_ego_params(graft::json_input::Reader(null_member), p).d_max, 6.0);
}

TEST(EgoParams, BadOverridesNameTheField) {
  // "<pointer>: <problem>" of the refusal, with the pointer checked to be `pointer`.
  auto message = [](const nlohmann::json& j, const std::string& pointer) {
    try {
      graft::wire::read_ego_params(graft::json_input::Reader(j, "/params"), Params());
    } catch (const graft::json_input::InputError& e) {
      EXPECT_EQ(e.pointer(), pointer) << e.what();
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"d_max", 0.2}}, "/params/d_max"), "/params/d_max: must be greater than d_min");
  EXPECT_EQ(message({{"cos_tau", 1.5}}, "/params/cos_tau"), "/params/cos_tau: must be in [-1, 1]");
  EXPECT_EQ(message({{"min_corners", 9}}, "/params/min_corners"),
            "/params/min_corners: must be an integer in [0, 8], got 9");
  EXPECT_NE(message({{"min_corners", 2.5}}, "/params/min_corners").find("must be an integer"), std::string::npos);
  EXPECT_NE(message({{"dedup_window", -1}}, "/params/dedup_window").find("got -1"), std::string::npos);
  EXPECT_NE(message({{"k", 0}}, "/params/k").find("must be an integer in [1, "), std::string::npos);
  // Never narrowed: 2^32 + 5 is not k = 5.
  EXPECT_NE(message({{"k", 4294967301LL}}, "/params/k").find("got 4294967301"), std::string::npos);
  EXPECT_NE(message({{"d_min", "near"}}, "/params/d_min").find("must be a number, got string"), std::string::npos);
  EXPECT_EQ(message({{"fov", 1}}, "/params/fov"), "/params/fov: unknown field");
  EXPECT_EQ(message(nlohmann::json::array(), "/params"), "/params: must be an object, got array");
}

TEST(EgoParams, ValidateNamesWhereTheParametersCameFrom) {
  Params p;
  p.d_max = 0.1;
  try {
    p.validate("/ego");
    FAIL() << "validated";
  } catch (const graft::json_input::InputError& e) {
    EXPECT_EQ(e.pointer(), "/ego/d_max");
  }
}

}  // namespace

namespace {

// The score counts corners with PinholeCamera::in_image_cam (no division);
// it must agree with project() + in_image() away from the exact border.
TEST(EgoScore, DivisionFreeImageTestAgreesWithProjection) {
  PinholeCamera c = test_camera(80);
  c.center = {0.3, -0.2, 0.1};
  c.world_from_cam_rotation = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  uint64_t state = 12345;
  auto next = [&] {  // xorshift: deterministic, no std distribution
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return static_cast<double>(state % 2000001) / 1000000.0 - 1.0;
  };
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x(3 * next(), 3 * next(), 3 * next());
    const auto pixel = c.project(x);
    const bool expected = pixel && c.in_image(*pixel);
    EXPECT_EQ(c.in_image_cam(c.cam_from_world(x)), expected) << x.transpose();
    inside += expected;
  }
  EXPECT_GT(inside, 1000);  // both outcomes are exercised
  EXPECT_LT(inside, 19000);
}

}  // namespace

namespace corners_by_definition {

// Corners counted as Eq. (1) defines them: project each corner, keep it when it
// is in front of the camera and its pixel inside the image.
int corners_in_image(const OrientedBox& box, const PinholeCamera& camera) {
  int n = 0;
  for (const Vec3& corner : box.corners())
    if (const auto pixel = camera.project(corner); pixel && camera.in_image(*pixel)) ++n;
  return n;
}

TEST(EgoScore, CornerCountMatchesProjectingEachCornerOnRandomViews) {
  // Random rotated boxes around random rotated cameras, most partly in view;
  // the batched test must agree with the two-step definition (a corner exactly
  // on the image border has probability zero here).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  int partly = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    PinholeCamera camera = test_camera(80 + 40 * (unit(rng) + 1));
    camera.center = Vec3(unit(rng), unit(rng), unit(rng)) * 5;
    camera.world_from_cam_rotation = Eigen::AngleAxisd(3 * unit(rng), Vec3(unit(rng), unit(rng), 1).normalized())
                                         .toRotationMatrix();
    OrientedBox box;
    box.center = camera.center + camera.optical_axis() * (2 + 2 * unit(rng)) + Vec3(unit(rng), unit(rng), unit(rng));
    box.extents = Vec3(0.2 + unit(rng) + 1, 0.2 + unit(rng) + 1, 0.2 + unit(rng) + 1);
    box.world_from_box = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    Params all_gates_open;
    all_gates_open.d_min = 0;
    all_gates_open.d_max = 1e9;
    all_gates_open.cos_tau = -1;
    const int expected = corners_in_image(box, camera);
    partly += expected > 0 && expected < 8;
    EXPECT_EQ(score_view(box, camera, all_gates_open).corners_in_image, expected) << "trial " << trial;
  }
  EXPECT_GT(partly, 1000);  // the random views exercise the partial case, not only all-in or all-out
}

}  // namespace corners_by_definition
