// JSON views of the BEV results (the image bytes are added by the caller).
#include <cmath>
#include <cstdio>

#include "wire/wire.h"

namespace graft::wire {
namespace {

using bev::Image;
using bev::Mark;
using bev::ObserverTransform;
using bev::PixelBox;
using bev::RouteLeg;
using bev::RouteTurn;

std::string hex_colour(const std::array<std::uint8_t, 3>& rgb) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return text;
}

// Rotation leaves 1e-16 residues where a coordinate is exactly zero.
double clean(double v) { return std::fabs(v) < 1e-9 ? 0.0 : v; }

nlohmann::json to_json(const ObserverTransform& t) {
  return {{"theta_rad", t.theta},
          {"theta_deg", t.theta * 180.0 / M_PI},
          {"origin_world", {t.origin_world.x(), t.origin_world.y()}},
          {"scale_px_per_m", t.scale},
          {"origin_pixel", {t.origin_pixel.x(), t.origin_pixel.y()}}};
}

nlohmann::json to_json(const PixelBox& b) { return {b.x0, b.y0, b.x1, b.y1}; }

nlohmann::json to_json(const Mark& m) {
  nlohmann::json j = {{"mark", m.number},
                      {"name", m.name},
                      {"x", clean(m.position.x())},
                      {"y", clean(m.position.y())},
                      {"color", hex_colour(m.fill_rgb)},
                      {"estimated", m.estimated},
                      {"label", m.layout.label},
                      {"label_box", to_json(m.layout.label_box)},
                      {"footprint_box", to_json(m.layout.footprint_box)},
                      {"leader_line", m.layout.leader_line},
                      {"covers_footprint", m.layout.covers_footprint}};
  if (!m.object_id.empty()) j["object_id"] = m.object_id;
  if (m.estimated) j["estimate_note"] = m.estimate_note;
  return j;
}

nlohmann::json image_json(const Image& image) {
  return {{"width", image.width}, {"height", image.height}, {"png_bytes", image.png.size()}};
}

}  // namespace

nlohmann::json to_json(const bev::RelativeDirectionResult& r) {
  nlohmann::json key = nlohmann::json::array();
  for (const Mark& m : r.key) key.push_back(to_json(m));
  return {{"image", image_json(r.image)},
          {"instances", {{"standing", r.standing_id}, {"facing", r.facing_id}, {"target", r.target_id}}},
          {"key", key},
          {"transform", to_json(r.transform)},
          {"reading",
           {{"angle_deg", r.reading.angle_deg},
            {"hard", r.reading.hard},
            {"medium", r.reading.medium},
            {"easy", r.reading.easy}}},
          {"prompt", r.prompt}};
}

nlohmann::json to_json(const bev::RouteResult& r) {
  nlohmann::json marks = nlohmann::json::array(), steps = nlohmann::json::array(),
                 turns = nlohmann::json::array();
  for (const Mark& m : r.marks) marks.push_back(to_json(m));
  for (const RouteLeg& s : r.steps)
    steps.push_back({{"step", s.step},
                     {"mark", s.mark},
                     {"name", s.name},
                     {"x", clean(s.position.x())},
                     {"y", clean(s.position.y())},
                     {"estimated", s.estimated},
                     {"text", s.text}});
  for (const RouteTurn& t : r.turns)
    turns.push_back({{"at_mark", t.at_mark}, {"at", t.at}, {"angle_deg", t.angle_deg}, {"turn", route::turn_name(t.turn)}});
  return {{"image", image_json(r.image)},
          {"marks", marks},
          {"steps", steps},
          {"heading_source", bev::heading_source_name(r.heading_source, r.heading_reversed)},
          {"route_cost_m", r.route_cost},
          {"transform", to_json(r.transform)},
          {"reading", {{"turns", turns}}},
          {"prompt", r.prompt}};
}

}  // namespace graft::wire
