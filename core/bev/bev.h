// Task-conditioned, heading-aligned bird's-eye views rendered from the scene
// graph (paper: "BEV Module", appendix Algorithms A1 and A2), plus the
// deterministic reading of the same geometry.
//
// Observer frame: the scene is rotated about the observer so the
// facing direction points up; +x = right, +y = forward (image up), metres.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/route_vocabulary.h"
#include "geometry/geometry.h"
#include "scene/scene.h"

namespace graft::bev {

using geometry::Vec2;

// Canvas bounds. The minimum leaves room for the margins, legend and scale
// bar; the maximum comes from the server's configuration.
constexpr int kMinCanvasSide = 128;
struct CanvasLimits {
  int max_width = 4096;
  int max_height = 4096;
};

// World xy -> observer frame -> pixels. observer = R(theta) * (world - origin_world);
// pixel = origin_pixel + scale * (x, -y).
struct ObserverTransform {
  double theta = 0.0;               // radians, counter-clockwise rotation of world xy
  Vec2 origin_world = Vec2::Zero();  // rotation centre (standing / start object centre)
  double scale = 1.0;               // pixels per metre, the same for x and y
  Vec2 origin_pixel = Vec2::Zero();  // where the observer origin lands in the image

  Vec2 to_observer(const Vec2& world_xy) const;
  Vec2 to_pixel(const Vec2& observer_xy) const;
};

// Pixel box, half-open: columns x0 .. x1-1 and rows y0 .. y1-1 (touching
// boxes do not overlap).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Where a mark's label went in the image, so a caller can check legibility
// without reading pixels. Labels never overlap one another; one lies over a
// footprint only when no free position was found near it.
struct MarkLayout {
  std::string label;         // the text drawn: "<number> <name>", or "<number>" when the name had no room
  PixelBox label_box;        // the label's white backing box, text inside
  PixelBox footprint_box;    // bounding box of the drawn footprint (or estimate marker)
  bool leader_line = false;  // placed further out, joined to its footprint by a thin line
  bool covers_footprint = false;
};

// One drawn, numbered thing: a scene instance, or an estimated landmark.
struct Mark {
  int number = 0;         // 1-based mark drawn in the label "<number> <name>"
  std::string name;       // instance label ("chair#2"), or the landmark as asked if estimated
  std::string object_id;  // empty when estimated
  Vec2 position = Vec2::Zero();  // box centre in the observer frame, metres
  std::array<std::uint8_t, 3> fill_rgb{};  // its fill colour in the image
  bool estimated = false;
  std::string estimate_note;  // how the position was estimated
  MarkLayout layout;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> png;
};

// The canvas a request gets when it names no width or height.
struct CanvasSize {
  int width = 640, height = 480;
};

// The server config's "bev" section, read and checked here (as
// ego::Params is): the default canvas and the largest a request may ask for.
struct Settings {
  CanvasSize canvas;    // "width", "height": at most the limits
  CanvasLimits limits;  // "max_width", "max_height": in [1, 16384]
};

// ---------------------------------------------------------------- A1 -----

// In RelativeDirectionRequest::classes: draw the whole scene.
inline constexpr const char* kEveryClass = "*";

struct RelativeDirectionRequest {
  std::string standing, facing, target;  // class names or object ids
  // Classes drawn besides the three roles; empty draws the roles alone,
  // kEveryClass every object.
  std::vector<std::string> classes;
  int width = 640, height = 480;
};

// VSI-Bench answers for one angle: hard splits the circle into quadrants,
// medium into left [0, 135), back [135, 225) and right, easy into halves.
struct RelativeDirectionReading {
  double angle_deg = 0.0;  // CCW from (standing->facing) to (standing->target), [0, 360)
  std::string hard;        // front-left | back-left | back-right | front-right
  std::string medium;      // left | back | right
  std::string easy;        // left | right (of the forward direction)
};

struct RelativeDirectionResult {
  Image image;
  std::vector<Mark> key;  // marks 1, 2, 3 = standing, facing, target; then scene order
  ObserverTransform transform;
  RelativeDirectionReading reading;
  std::string standing_id, facing_id, target_id;
  std::string prompt;  // the instruction plus the textual key (paper appendix)
};

// Angle CCW from (facing - standing) to (target - standing), degrees in [0, 360).
// Throws BadArgument when either direction has zero length.
double relative_direction_angle(const Vec2& standing, const Vec2& facing, const Vec2& target);
RelativeDirectionReading read_relative_direction(double angle_deg);

// Bad input: unknown class 404; standing equal to facing, coinciding centres,
// a class with several distinct instances, or a canvas outside
// [kMinCanvasSide, limits] 400.
RelativeDirectionResult render_relative_direction(const scene::Scene& scene,
                                                  const RelativeDirectionRequest& request,
                                                  const CanvasLimits& limits);

// ---------------------------------------------------------------- A2 -----

using route::FacingMode;
using route::Turn;

struct RouteRequest {
  std::string start, facing;           // class names or object ids
  FacingMode facing_mode = FacingMode::Toward;
  std::vector<std::string> waypoints;  // in walking order
  std::string target;
  int width = 640, height = 480;
};

// Signed angle in degrees, CCW positive: |angle| >= 135 back, > 0 left, else right.
constexpr double kTurnBackDeg = 135.0;
Turn classify_turn(double signed_angle_deg);

// One leg of the drawn walk, as the route key lists it ("steps" in the reply).
// Not a route step of a question (query::RouteStep, an instruction as
// written): a leg is geometry, a place walked to with its mark and position;
// what the two share, Turn and FacingMode, is in common/route_vocabulary.h.
struct RouteLeg {
  int step = 0;  // 1-based
  int mark = 0;
  std::string name;
  Vec2 position = Vec2::Zero();  // initial observer frame
  bool estimated = false;
  std::string text;  // "Step k: Go forward to mark j (name) at (x, y)."
};

// The turn made before walking a leg: at the start (from the initial heading)
// and at every waypoint (from the leg just walked). A leg of zero length (two
// estimates at one spot) keeps the previous direction: angle 0.
struct RouteTurn {
  int at_mark = 0;
  std::string at;
  double angle_deg = 0.0;  // signed, CCW positive, (-180, 180]
  Turn turn = Turn::Left;
};

// Where the initial heading came from: two distinct objects or the start
// object's normal, else a fallback (away from the scene's centroid, the
// world's y axis) when neither gives one.
enum class HeadingSource { StartToFacing, StartNormal, AwayFromSceneCentroid, WorldY };
// start_to_facing | start_normal | away_from_scene_centroid | world_y, with
// the suffix "_reversed" for FacingMode::BackTo.
std::string heading_source_name(HeadingSource source, bool reversed);

struct RouteResult {
  Image image;
  std::vector<Mark> marks;  // route points in visiting order, then facing, then the rest
  std::vector<RouteLeg> steps;
  std::vector<RouteTurn> turns;  // turns[0] at the start, turns[i] at waypoint i
  ObserverTransform transform;
  HeadingSource heading_source = HeadingSource::StartToFacing;
  bool heading_reversed = false;  // FacingMode::BackTo
  double route_cost = 0.0;     // what landmark resolution minimised (metres)
  std::string prompt;          // the instruction, marks and step list (paper appendix)
};

// Landmarks absent from the graph are estimated, never rejected. Bad input:
// an empty start, facing, target or waypoint, or a canvas out of bounds 400;
// a scene without objects 400.
RouteResult render_route(const scene::Scene& scene, const RouteRequest& request,
                         const CanvasLimits& limits);

}  // namespace graft::bev
