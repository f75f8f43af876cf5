// Private to the ego module: the score with the box and the camera prepared
// once, so ranking many frames shares each frame's work across its targets
// and tests the 8 corners of a box four at a time.
#pragma once

#include <vector>

#include "ego/ego.h"

namespace graft::ego::detail {

// Four doubles in one register where the CPU has them (AVX2; two SSE2
// registers otherwise): lanes are four corners of a box. Aligned to 32 bytes
// by hand: the type's own alignment is 16 in the baseline ABI, and the AVX2
// code loads it with aligned moves.
using Lanes = double __attribute__((vector_size(32), aligned(32)));

// A box as the score needs it: centre, the three half-extent vectors (world),
// and its corners in world coordinates, corner i taking + on axis k when bit
// k of i is set (OrientedBox::corners()); corners 0-3 in lanes [0], 4-7 in [1]
// (so the eight follow each other in memory, for a test of all eight at once).
struct PreparedBox {
  Vec3 center;
  geometry::Mat3 half_axes;  // column k = box axis k * half extent k
  Lanes corner_x[2], corner_y[2], corner_z[2];
  explicit PreparedBox(const geometry::OrientedBox& box);
};

// A camera as the corner test needs it. With x_cam = R^T (X - C), a world
// point X is in front and inside the image when
//   U = fx x + cx z >= 0,  V = fy y + cy z >= 0,  W z - U > 0,  H z - V > 0
// (z > 0 follows from the first and third). Each is affine in X:
// row[f] = {coefficient of X.x, of X.y, of X.z, constant}, each broadcast to
// all lanes so one multiply serves four corners.
struct PreparedCamera {
  const geometry::PinholeCamera* camera = nullptr;
  Lanes row[4][4] = {};
  Vec2 image_center = Vec2::Zero();
  double inverse_half_diagonal = 0;  // 1 / rho of Eq. (4)
};
PreparedCamera prepare_camera(const geometry::PinholeCamera& camera);

// A target with what every frame needs precomputed.
struct PreparedTarget {
  PreparedBox box;
  std::vector<char> listed;  // per frame position; empty when the object has no given set
};
PreparedTarget prepare(const scene::Scene& scene, const scene::ObjectNode& object);

// Full: every term, for reporting. GateOnly: for ranking, where only
// `visible` and `score` are read; stops as soon as the view is known to be
// gated out, and skips the terms the two do not need (cos_angle).
enum class Detail { Full, GateOnly };
ViewScore score_box(const PreparedBox& box, const PreparedCamera& camera, const Params& params, Detail detail);
// score_box of a target in the frame at `position`, with its given visible-frame set applied.
ViewScore score_target(const PreparedTarget& target, const PreparedCamera& camera, size_t position,
                       const Params& params, Detail detail = Detail::GateOnly);

// Algorithm A3's c_t and s_t for every frame: count[t] visible targets, sum[t]
// their summed score (both sized to the frame count).
void visible_counts(const scene::Scene& scene, const std::vector<PreparedTarget>& targets, const Params& params,
                    std::vector<int>& count, std::vector<double>& sum);
// For each target, the frame positions from `first` on where it is visible (its V_i), in order.
void visible_positions(const scene::Scene& scene, size_t first, const std::vector<PreparedTarget>& targets,
                       const Params& params, std::vector<std::vector<size_t>>& positions);

}  // namespace graft::ego::detail
