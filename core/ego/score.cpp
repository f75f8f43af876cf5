// Table A1 parameters and the per-object, per-frame score of Eq. (1)-(5).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "ego/ego.h"
#include "ego/score_internal.h"

namespace graft::ego {
void Params::validate(const std::string& pointer) const {
  auto bad = [&pointer](const char* name, const std::string& problem) {
    throw json_input::InputError(json_input::pointer_append(pointer, name), problem);
  };
  if (!(d_min >= 0)) bad("d_min", "must be >= 0");
  if (!(d_max > d_min)) bad("d_max", "must be greater than d_min");
  if (!(cos_tau >= -1 && cos_tau <= 1)) bad("cos_tau", "must be in [-1, 1]");
  if (min_corners < 0 || min_corners > 8) bad("min_corners", "must be in [0, 8]");
  if (dedup_window < 0) bad("dedup_window", "must be >= 0");
  if (!std::isfinite(visibility_threshold) || visibility_threshold < 0)
    bad("visibility_threshold", "must be a finite number >= 0");
  if (k < 1) bad("k", "must be >= 1");
}

namespace detail {
namespace {

#if defined(__GNUC__)
#define GRAFT_ALWAYS_INLINE inline __attribute__((always_inline))
#define GRAFT_LAMBDA_INLINE __attribute__((always_inline))
#else
#define GRAFT_ALWAYS_INLINE inline
#define GRAFT_LAMBDA_INLINE
#endif

// The corner test takes four corners per instruction (AVX2, or two SSE2
// registers), or all eight (AVX-512). Masks hold lanes of all-ones (true) or
// zero (false), as vector comparisons return them.
template <int kWidth>
struct Wide;
template <>
struct Wide<4> {
  using Lanes = detail::Lanes;
  using Mask = long long __attribute__((vector_size(32)));
};
template <>
struct Wide<8> {
  using Lanes = double __attribute__((vector_size(64)));
  using Mask = long long __attribute__((vector_size(64)));
};

// Which corners are in front of the camera and inside the image: inside[i]
// is all-ones for corner i; returns their count. U >= 0 is tested as U >
// -denorm_min (the same for every double, NaN included), so all four rows
// compare strictly. Both widths evaluate each row as ((a x + b y) + c z) + d.
template <int kWidth>
GRAFT_ALWAYS_INLINE int corners_inside(const PreparedBox& box, const PreparedCamera& camera, long long inside[8]) {
  using Lanes = typename Wide<kWidth>::Lanes;
  using Mask = typename Wide<kWidth>::Mask;
  constexpr double kBelowZero = -std::numeric_limits<double>::denorm_min();
  Mask total{};
  for (int h = 0; h < 8 / kWidth; ++h) {
    Lanes x, y, z;  // corners h * kWidth onwards
    std::memcpy(&x, reinterpret_cast<const char*>(box.corner_x) + sizeof x * h, sizeof x);
    std::memcpy(&y, reinterpret_cast<const char*>(box.corner_y) + sizeof y * h, sizeof y);
    std::memcpy(&z, reinterpret_cast<const char*>(box.corner_z) + sizeof z * h, sizeof z);
    Mask all = ~Mask{};
    auto test_row = [&](int f) GRAFT_LAMBDA_INLINE {
      const detail::Lanes* row = camera.row[f];
      Lanes value;
      if constexpr (kWidth == 4) {
        value = row[0] * x + row[1] * y + row[2] * z + row[3];
      } else {  // a scalar operand goes to every lane
        value = row[0][0] * x + row[1][0] * y + row[2][0] * z + row[3][0];
      }
      static constexpr double kBound[4] = {kBelowZero, kBelowZero, 0.0, 0.0};
      all &= value > kBound[f] - Lanes{};  // the bound in every lane (x - 0 is x)
    };
    if constexpr (kWidth == 8) {
      // Rolled: unrolled, GCC 12 splits these AVX-512 comparisons into scalar ones.
#pragma GCC unroll 1
      for (int f = 0; f < 4; ++f) test_row(f);
    } else {
      for (int f = 0; f < 4; ++f) test_row(f);
    }
    std::memcpy(inside + kWidth * h, &all, sizeof all);
    total += all;
  }
  if constexpr (kWidth == 8) {  // halving sums
    total += __builtin_shuffle(total, Mask{4, 5, 6, 7, 0, 1, 2, 3});
    total += __builtin_shuffle(total, Mask{2, 3, 0, 1, 6, 7, 4, 5});
    return -static_cast<int>(total[0] + total[1]);
  } else {
    return -static_cast<int>(total[0] + total[1] + total[2] + total[3]);
  }
}

// The angle gate, cos = dot / distance >= cos_tau, with the division only
// where dot and cos_tau * distance are within rounding of each other: the
// answer is always the one the division gives.
GRAFT_ALWAYS_INLINE bool facing(double dot, double distance, double cos_tau) {
  if (!(distance > 0)) return -1.0 >= cos_tau;  // the camera at the centre faces nothing
  const double bound = cos_tau * distance;
  const double slack = 1e-12 * (std::abs(bound) + std::abs(dot));
  if (dot > bound + slack) return true;
  if (dot < bound - slack) return false;
  return dot / distance >= cos_tau;
}

template <int kWidth>
GRAFT_ALWAYS_INLINE ViewScore score_prepared(const PreparedBox& box, const PreparedCamera& prepared,
                                             const Params& params, Detail detail) {
  const geometry::PinholeCamera& camera = *prepared.camera;
  ViewScore view;
  const Vec3 offset = box.center - camera.center;
  view.distance = offset.norm();
  const double dot = camera.optical_axis().dot(offset);
  if (detail == Detail::Full) {
    // A camera inside the object's centre has no direction to it; it faces nothing.
    view.cos_angle = view.distance > 0 ? dot / view.distance : -1.0;
    view.angle_pass = view.cos_angle >= params.cos_tau;
  } else {
    view.angle_pass = facing(dot, view.distance, params.cos_tau);
  }
  view.depth_pass = view.distance >= params.d_min && view.distance <= params.d_max;
  // The two cheap conditions first: when either fails the frame is gated out
  // whatever the corners say, and ranking needs no more.
  if (detail == Detail::GateOnly && !(view.depth_pass && view.angle_pass)) return view;

  long long inside[8];
  const int n = corners_inside<kWidth>(box, prepared, inside);
  view.corners_in_image = n;
  view.corners_pass = n >= params.min_corners;
  view.visible = view.corners_pass && view.depth_pass && view.angle_pass;
  view.coverage = n / 8.0;
  if (detail == Detail::GateOnly && !view.visible) return view;

  view.proximity = 1.0 / std::max(view.distance, 1.0);
  // u: the projected centre, else the centroid of the in-image corners.
  const geometry::Mat3 cam_from_world = camera.world_from_cam_rotation.transpose();
  const Vec3 center_cam = cam_from_world * offset;
  if (camera.in_image_cam(center_cam)) {
    view.anchor_pixel = camera.project_cam(center_cam);
    view.anchor_is_center = true;
  } else if (n > 0) {
    const geometry::Mat3 axes_cam = cam_from_world * box.half_axes;
    Vec2 sum = Vec2::Zero();
    int projected = 0;
    for (int i = 0; i < 8; ++i) {
      if (!inside[i]) continue;
      Vec3 corner = center_cam;
      for (int k = 0; k < 3; ++k) corner += (i >> k & 1 ? 1.0 : -1.0) * axes_cam.col(k);
      if (const auto pixel = camera.project_cam(corner)) {
        sum += *pixel;
        ++projected;
      }
    }
    if (projected > 0) view.anchor_pixel = sum / projected;
  }
  if (view.anchor_pixel) {
    const double off_center = (*view.anchor_pixel - prepared.image_center).norm();
    view.centrality = std::max(0.0, 1.0 - off_center * prepared.inverse_half_diagonal);
  }
  view.score = view.visible ? view.proximity * view.centrality * view.coverage : 0.0;
  return view;
}

GRAFT_ALWAYS_INLINE void fill_camera(PreparedCamera& prepared, const geometry::PinholeCamera& camera) {
  prepared.camera = &camera;
  prepared.image_center = Vec2(camera.width / 2.0, camera.height / 2.0);
  prepared.inverse_half_diagonal = 1.0 / prepared.image_center.norm();
  const geometry::Mat3& r = camera.world_from_cam_rotation;  // column i: camera axis i in world
  const double w = camera.width, h = camera.height;
  // Plain scalars rather than Eigen temporaries: the rows are splatted straight
  // from registers (a 256-bit load of a value just stored as 128 bits stalls).
  for (int k = 0; k < 3; ++k) {
    const double u = camera.fx * r(k, 0) + camera.cx * r(k, 2);
    const double v = camera.fy * r(k, 1) + camera.cy * r(k, 2);
    const double q = w * r(k, 2) - u, s = h * r(k, 2) - v;
    prepared.row[0][k] = Lanes{u, u, u, u};
    prepared.row[1][k] = Lanes{v, v, v, v};
    prepared.row[2][k] = Lanes{q, q, q, q};
    prepared.row[3][k] = Lanes{s, s, s, s};
  }
  const Vec3& c = camera.center;
  for (int f = 0; f < 4; ++f) {
    const double constant = -(prepared.row[f][0][0] * c.x() + prepared.row[f][1][0] * c.y() + prepared.row[f][2][0] * c.z());
    prepared.row[f][3] = Lanes{constant, constant, constant, constant};
  }
}

GRAFT_ALWAYS_INLINE void apply_listing(ViewScore& view, bool listed) {
  view.listed = listed;
  view.visible = view.visible && listed;
  if (!view.visible) view.score = 0.0;
}

template <int kWidth>
GRAFT_ALWAYS_INLINE ViewScore score_target_inline(const PreparedTarget& target, const PreparedCamera& camera,
                                                  size_t position, const Params& params, Detail detail) {
  ViewScore view = score_prepared<kWidth>(target.box, camera, params, detail);
  if (!target.listed.empty()) apply_listing(view, target.listed[position] != 0);
  return view;
}

}  // namespace

PreparedBox::PreparedBox(const geometry::OrientedBox& box)
    : center(box.center), half_axes(box.axes() * box.half_extents().asDiagonal()) {
  for (int i = 0; i < 8; ++i) {
    Vec3 corner = center;
    for (int k = 0; k < 3; ++k) corner += (i >> k & 1 ? 1.0 : -1.0) * half_axes.col(k);
    corner_x[i / 4][i % 4] = corner.x();
    corner_y[i / 4][i % 4] = corner.y();
    corner_z[i / 4][i % 4] = corner.z();
  }
}

PreparedCamera prepare_camera(const geometry::PinholeCamera& camera) {
  PreparedCamera prepared;
  fill_camera(prepared, camera);
  return prepared;
}

PreparedTarget prepare(const scene::Scene& scene, const scene::ObjectNode& object) {
  PreparedTarget t{PreparedBox(object.box), {}};
  if (object.visible_frames_given) {
    const scene::VisibleFrames& listed = scene.visible_frames_of(object);
    const std::set<int> given(listed.begin(), listed.end());
    t.listed.reserve(scene.frames().size());
    for (const scene::Frame& frame : scene.frames()) t.listed.push_back(given.count(frame.index) > 0);
  }
  return t;
}

ViewScore score_box(const PreparedBox& box, const PreparedCamera& camera, const Params& params, Detail detail) {
  return score_prepared<4>(box, camera, params, detail);
}

ViewScore score_target(const PreparedTarget& target, const PreparedCamera& camera, size_t position,
                       const Params& params, Detail detail) {
  return score_target_inline<4>(target, camera, position, params, detail);
}

// Every frame from position `first` on with every target, the frame's camera
// prepared once for all of them; `visit(frame position, target index, score)`
// sees each visible view (the score alone, so the view itself never has to
// live in memory). Walks the frames block by block, never indexing each one.
template <int kWidth, class Visit>
GRAFT_ALWAYS_INLINE void for_each_view(const scene::Scene& scene, size_t first,
                                       const std::vector<PreparedTarget>& targets, const Params& params,
                                       Visit&& visit) {
  PreparedCamera camera;
  const auto& frames = scene.frames();
  for (size_t c = first < frames.size() ? frames.chunk_of(first) : frames.chunk_count(); c < frames.chunk_count(); ++c) {
    const std::vector<scene::Frame>& chunk = frames.chunk(c);
    size_t t = std::max(first, frames.chunk_start(c));
    for (auto frame = chunk.begin() + static_cast<std::ptrdiff_t>(t - frames.chunk_start(c)); frame != chunk.end(); ++frame, ++t) {
      fill_camera(camera, frame->camera);
      for (size_t i = 0; i < targets.size(); ++i) {
        const ViewScore view = score_target_inline<kWidth>(targets[i], camera, t, params, Detail::GateOnly);
        if (view.visible) visit(t, i, view.score);
      }
    }
  }
}

template <int kWidth>
GRAFT_ALWAYS_INLINE void count_views(const scene::Scene& scene, const std::vector<PreparedTarget>& targets,
                                     const Params& params, std::vector<int>& count, std::vector<double>& sum) {
  count.assign(scene.frames().size(), 0);
  sum.assign(scene.frames().size(), 0.0);
  for_each_view<kWidth>(scene, 0, targets, params, [&](size_t t, size_t, double score) GRAFT_LAMBDA_INLINE {
    ++count[t];
    sum[t] += score;
  });
}

template <int kWidth>
GRAFT_ALWAYS_INLINE void position_views(const scene::Scene& scene, size_t first,
                                        const std::vector<PreparedTarget>& targets, const Params& params,
                                        std::vector<std::vector<size_t>>& positions) {
  positions.assign(targets.size(), {});
  for_each_view<kWidth>(scene, first, targets, params,
                        [&](size_t t, size_t i, double) GRAFT_LAMBDA_INLINE { positions[i].push_back(t); });
}

// On x86-64 with GCC the frame loop is compiled three times, for AVX-512
// (x86-64-v4), AVX2 and the baseline, and the one the CPU runs is picked per
// call. All round identically (score.cpp is built without fused multiply-add),
// so a ranking never depends on the machine.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GRAFT_X86_DISPATCH 1
namespace {
__attribute__((target("arch=x86-64-v4"))) void count_views_avx512(
    const scene::Scene& scene, const std::vector<PreparedTarget>& targets, const Params& params,
    std::vector<int>& count, std::vector<double>& sum) {
  count_views<8>(scene, targets, params, count, sum);
}
__attribute__((target("avx2"))) void count_views_avx2(const scene::Scene& scene,
                                                      const std::vector<PreparedTarget>& targets,
                                                      const Params& params, std::vector<int>& count,
                                                      std::vector<double>& sum) {
  count_views<4>(scene, targets, params, count, sum);
}
__attribute__((target("arch=x86-64-v4"))) void position_views_avx512(
    const scene::Scene& scene, size_t first, const std::vector<PreparedTarget>& targets, const Params& params,
    std::vector<std::vector<size_t>>& positions) {
  position_views<8>(scene, first, targets, params, positions);
}
__attribute__((target("avx2"))) void position_views_avx2(const scene::Scene& scene, size_t first,
                                                         const std::vector<PreparedTarget>& targets,
                                                         const Params& params,
                                                         std::vector<std::vector<size_t>>& positions) {
  position_views<4>(scene, first, targets, params, positions);
}
}  // namespace
#endif

void visible_counts(const scene::Scene& scene, const std::vector<PreparedTarget>& targets, const Params& params,
                    std::vector<int>& count, std::vector<double>& sum) {
#ifdef GRAFT_X86_DISPATCH
  if (__builtin_cpu_supports("x86-64-v4")) return count_views_avx512(scene, targets, params, count, sum);
  if (__builtin_cpu_supports("avx2")) return count_views_avx2(scene, targets, params, count, sum);
#endif
  count_views<4>(scene, targets, params, count, sum);
}

void visible_positions(const scene::Scene& scene, size_t first, const std::vector<PreparedTarget>& targets,
                       const Params& params, std::vector<std::vector<size_t>>& positions) {
#ifdef GRAFT_X86_DISPATCH
  if (__builtin_cpu_supports("x86-64-v4")) return position_views_avx512(scene, first, targets, params, positions);
  if (__builtin_cpu_supports("avx2")) return position_views_avx2(scene, first, targets, params, positions);
#endif
  position_views<4>(scene, first, targets, params, positions);
}

}  // namespace detail

ViewScore score_view(const geometry::OrientedBox& box, const geometry::PinholeCamera& camera,
                     const Params& params) {
  return detail::score_box(detail::PreparedBox(box), detail::prepare_camera(camera), params, detail::Detail::Full);
}

ViewScore score_object(const scene::Scene& scene, const scene::ObjectNode& object, const scene::Frame& frame,
                       const Params& params) {
  ViewScore view = score_view(object.box, frame.camera, params);
  if (object.visible_frames_given) {
    const auto& v = scene.visible_frames_of(object);
    detail::apply_listing(view, std::find(v.begin(), v.end(), frame.index) != v.end());
  }
  return view;
}

}  // namespace graft::ego
