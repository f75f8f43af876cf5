// Internal to graft_bev: the drawing shared by the relative-direction and
// route views. Everything here is in the observer frame.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bev/bev.h"

namespace graft::bev::detail {

using Rgb = std::array<std::uint8_t, 3>;

// Fill colour of the i-th drawn object: light, saturated and distinct for the
// first few hundred, and never near white, black or the arrow's dark blue.
Rgb fill_colour(int index);

struct Shape {
  std::vector<Vec2> polygon;  // footprint (or an estimated landmark's marker), observer frame
  std::string number;         // the mark's number, drawn even when the name has no room
  std::string label;          // "<mark> <name>"
  Rgb fill{};
};

// The marker polygon drawn for an estimated landmark: a small diamond.
std::vector<Vec2> estimate_marker(const Vec2& center);

struct View {
  std::vector<Shape> shapes;
  std::optional<std::pair<Vec2, Vec2>> arrow;  // dashed arrow, from -> to
  std::string legend;                          // what "up" means
};

// Throws BadArgument naming `width`/`height` when outside the limits.
void check_canvas(int width, int height, const CanvasLimits& limits);

// The rotation taking world xy `heading` to +y about `origin_world` (scale unset).
ObserverTransform heading_up(const Vec2& origin_world, const Vec2& heading);

// Sets scale and origin_pixel so every shape and the arrow fit the canvas
// with a margin, leaving bands for the legend (top) and scale bar (bottom).
void fit(const View& view, int width, int height, ObserverTransform& transform);

// Labels: FONT_HERSHEY_SIMPLEX at this scale, digits 9 px tall (the
// legibility floor, the same on every canvas size).
constexpr double kLabelFontScale = 0.4;

struct Drawing {
  Image image;
  std::vector<MarkLayout> layout;  // one per view.shapes entry, in its order
};

// Draws and PNG-encodes the view; labels are placed in shape order (labels.h).
Drawing draw(const View& view, const ObserverTransform& transform, int width, int height);

// A world box's footprint in the observer frame.
std::vector<Vec2> observer_footprint(const geometry::OrientedBox& box,
                                     const ObserverTransform& transform);

// "+1.2" style number for the textual keys.
std::string signed_fixed(double value, int decimals);

}  // namespace graft::bev::detail
