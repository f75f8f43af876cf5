// Table A1 parameters and the per-object, per-frame score of Eq. (1)-(5).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

Params Params::from_json(const json_input::Reader& overrides, const Params& base) {
  if (overrides.value().is_null()) return base;
  overrides.allow_only({"d_min", "d_max", "cos_tau", "min_corners", "dedup_window",
                        "visibility_threshold", "k"});
  constexpr long long kMaxInt = std::numeric_limits<int>::max();
  Params p = base;
  if (auto v = overrides.optional("d_min")) p.d_min = v->number();
  if (auto v = overrides.optional("d_max")) p.d_max = v->number();
  if (auto v = overrides.optional("cos_tau")) p.cos_tau = v->number();
  if (auto v = overrides.optional("min_corners")) p.min_corners = static_cast<int>(v->integer(0, 8));
  if (auto v = overrides.optional("dedup_window")) p.dedup_window = static_cast<int>(v->integer(0, kMaxInt));
  if (auto v = overrides.optional("visibility_threshold")) p.visibility_threshold = v->number();
  if (auto v = overrides.optional("k")) p.k = static_cast<int>(v->integer(1, kMaxInt));
  p.validate(overrides.pointer());
  return p;
}

Params Params::from_request(const json_input::Reader& body, const Params& base) {
  Params params = base;
  if (const auto overrides = body.optional("params")) params = from_json(*overrides, base);
  if (const auto k = body.optional("k")) params.k = static_cast<int>(k->integer(1, 1000000));
  params.validate();
  return params;
}

nlohmann::json Params::to_json() const {
  return {{"d_min", d_min},
          {"d_max", d_max},
          {"cos_tau", cos_tau},
          {"min_corners", min_corners},
          {"dedup_window", dedup_window},
          {"visibility_threshold", visibility_threshold},
          {"k", k}};
}

namespace detail {

ViewScore score_box(const PreparedBox& box, const geometry::PinholeCamera& camera, const Params& params,
                    Detail detail) {
  ViewScore view;
  const Vec3 offset = box.center - camera.center;
  view.distance = offset.norm();
  // A camera inside the object's centre has no direction to it; it faces nothing.
  view.cos_angle = view.distance > 0 ? camera.optical_axis().dot(offset) / view.distance : -1.0;
  view.depth_pass = view.distance >= params.d_min && view.distance <= params.d_max;
  view.angle_pass = view.cos_angle >= params.cos_tau;
  view.proximity = 1.0 / std::max(view.distance, 1.0);
  // The two cheap conditions first: when either fails the frame is gated out
  // whatever the corners say, and ranking needs no more.
  if (detail == Detail::GateOnly && !(view.depth_pass && view.angle_pass)) return view;

  // Corners in camera coordinates by linearity, centre +- the rotated half
  // axes; corner i takes + on axis k when bit k of i is set (OrientedBox::corners()).
  const geometry::Mat3 cam_from_world = camera.world_from_cam_rotation.transpose();
  const Vec3 center_cam = cam_from_world * offset;
  const geometry::Mat3 axes_cam = cam_from_world * box.half_axes;
  const Vec3 a = axes_cam.col(0), b = axes_cam.col(1), c = axes_cam.col(2);
  const Vec3 low[4] = {center_cam - a - b - c, center_cam + a - b - c, center_cam - a + b - c, center_cam + a + b - c};
  std::array<Vec3, 8> corners;
  unsigned in_image = 0;  // bit i: corner i is in front of the camera and inside the image
  int n = 0;
  for (int i = 0; i < 8; ++i) {
    corners[i] = i < 4 ? low[i] : Vec3(low[i - 4] + 2 * c);
    const bool inside = camera.in_image_cam(corners[i]);
    in_image |= static_cast<unsigned>(inside) << i;
    n += inside;
  }
  view.corners_in_image = n;
  view.corners_pass = n >= params.min_corners;
  view.visible = view.corners_pass && view.depth_pass && view.angle_pass;
  view.coverage = n / 8.0;
  if (detail == Detail::GateOnly && !view.visible) return view;

  // u: the projected centre, else the centroid of the in-image corners.
  if (camera.in_image_cam(center_cam)) {
    view.anchor_pixel = camera.project_cam(center_cam);
    view.anchor_is_center = true;
  } else if (n > 0) {
    Vec2 sum = Vec2::Zero();
    for (int i = 0; i < 8; ++i)
      if (in_image >> i & 1) sum += *camera.project_cam(corners[i]);
    view.anchor_pixel = sum / n;
  }
  const Vec2 image_center(camera.width / 2.0, camera.height / 2.0);
  const double rho = image_center.norm();  // half-diagonal
  if (view.anchor_pixel) view.centrality = std::max(0.0, 1.0 - (*view.anchor_pixel - image_center).norm() / rho);
  view.score = view.visible ? view.proximity * view.centrality * view.coverage : 0.0;
  return view;
}

void apply_listing(ViewScore& view, bool listed) {
  view.listed = listed;
  view.visible = view.visible && listed;
  if (!view.visible) view.score = 0.0;
}

}  // namespace detail

ViewScore score_view(const geometry::OrientedBox& box, const geometry::PinholeCamera& camera,
                     const Params& params) {
  return detail::score_box(detail::PreparedBox(box), camera, params, detail::Detail::Full);
}

ViewScore score_object(const scene::ObjectNode& object, const scene::Frame& frame, const Params& params) {
  ViewScore view = score_view(object.box, frame.camera, params);
  if (object.visible_frames_given) {
    const auto& v = object.visible_frames;
    detail::apply_listing(view, std::find(v.begin(), v.end(), frame.index) != v.end());
  }
  return view;
}

nlohmann::json to_json(const ViewScore& view) {
  nlohmann::json out = {
      {"visible", view.visible},
      {"n", view.corners_in_image},
      {"d", view.distance},
      {"cos_angle", view.cos_angle},
      {"gate", {{"corners", view.corners_pass}, {"depth", view.depth_pass}, {"angle", view.angle_pass},
                {"listed", view.listed}}},
      {"prox", view.proximity},
      {"ctr", view.centrality},
      {"cov", view.coverage},
      {"score", view.score},
  };
  if (view.anchor_pixel) {
    out["pixel"] = {view.anchor_pixel->x(), view.anchor_pixel->y()};
    out["pixel_source"] = view.anchor_is_center ? "center" : "corner_centroid";
  } else {
    out["pixel"] = nullptr;
    out["pixel_source"] = nullptr;
  }
  return out;
}

}  // namespace graft::ego
