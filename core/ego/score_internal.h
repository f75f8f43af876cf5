// Private to the ego module: the score with the box corners precomputed, so
// ranking many frames does not rebuild them per frame.
#pragma once

#include <array>

#include "ego/ego.h"

namespace graft::ego::detail {

ViewScore score_corners(const std::array<Vec3, 8>& corners, const Vec3& center,
                        const geometry::PinholeCamera& camera, const Params& params);
// Gates the view out when the object's given visible-frame set omits the frame.
void apply_listing(ViewScore& view, bool listed);

}  // namespace graft::ego::detail
