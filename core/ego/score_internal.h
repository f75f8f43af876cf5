// Private to the ego module: the score with the box prepared once, so ranking
// many frames does not rebuild it per frame.
#pragma once

#include "ego/ego.h"

namespace graft::ego::detail {

// A box as the score needs it: centre and the three half-extent vectors
// (world), whose signed sums give the 8 corners.
struct PreparedBox {
  Vec3 center;
  geometry::Mat3 half_axes;  // column k = box axis k * half extent k
  explicit PreparedBox(const geometry::OrientedBox& box)
      : center(box.center), half_axes(box.axes() * box.half_extents().asDiagonal()) {}
};

// Full: every term, for reporting. GateOnly: stops as soon as the view is
// known to be gated out (the remaining terms are then left at zero).
enum class Detail { Full, GateOnly };
ViewScore score_box(const PreparedBox& box, const geometry::PinholeCamera& camera, const Params& params,
                    Detail detail);
// InvalidRequest naming the scene when it has no posed frames.
void require_frames(const scene::Scene& scene);
// Gates the view out when the object's given visible-frame set omits the frame.
void apply_listing(ViewScore& view, bool listed);

}  // namespace graft::ego::detail
