// Internal to graft_bev: where each mark's label goes. Pure pixel geometry
// (no drawing): boxes in, boxes out, so the layout is the same for the image
// and for the reply that describes it.
//
// Each label tries positions around its footprint's bounding box, nearest
// first: 16 per ring (the 8 compass points, then sliding along each side),
// on rings from kNearGapPx out (the full label to kNamedGapPx, the number
// alone to kFarGapPx); from kLeaderGapPx out a thin leader line joins it to
// its footprint. A position is taken only if it stays on the canvas, off the
// reserved bands (legend, scale bar) and off every label and leader placed
// before it. It is clear when it also touches no footprint, crosses no arrow
// stroke and cannot be mistaken for another box's label (without a leader no
// other footprint is about as near; a leader crosses no other footprint but
// the ones its own lies on). Preference, in order: the full label
// "<number> <name>" at the first clear position; the number alone, the same;
// the number where it covers the fewest footprints (covers_footprint); if the
// rings have no free position at all, the same over a grid across the
// canvas. Labels are placed in mark order, so the route's and the question's
// own marks choose first.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "bev/bev.h"

namespace graft::bev::detail {

constexpr int kNearGapPx = 2;
constexpr int kLeaderGapPx = 9;
constexpr int kNamedGapPx = 80;  // the full label goes no further out than this
constexpr int kFarGapPx = 150;

using Segment = std::pair<Vec2, Vec2>;

// One mark to label: its footprint in pixels (convex) and the widths of its
// two label texts, without padding.
struct LabelledFootprint {
  std::vector<Vec2> polygon;
  int full_width = 0;
  int number_width = 0;
};

struct LabelCanvas {
  int width = 0, height = 0;
  int label_height = 0;            // a label box's height, padding included
  int padding = 1;                 // added on each side of the text's width
  std::vector<PixelBox> reserved;  // never under a label
  std::vector<Segment> arrow;      // its strokes, avoided while any other choice is free
};

struct PlacedLabel {
  PixelBox box;
  PixelBox footprint_box;
  bool with_name = true;
  std::optional<Segment> leader;  // label box edge -> nearest footprint point
  bool covers_footprint = false;
};

// One placement per footprint, in the same order. Deterministic.
std::vector<PlacedLabel> place_labels(const std::vector<LabelledFootprint>& marks, const LabelCanvas& canvas);

// Half-open boxes: touching is not overlapping.
inline bool overlaps(const PixelBox& a, const PixelBox& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

}  // namespace graft::bev::detail
