#include "common/route_vocabulary.h"

namespace graft::route {

const char* turn_name(Turn turn) {
  switch (turn) {
    case Turn::Left: return "left";
    case Turn::Right: return "right";
    case Turn::Back: return "back";
  }
  return "back";
}

const char* facing_mode_name(FacingMode mode) { return mode == FacingMode::BackTo ? "back_to" : "toward"; }

}  // namespace graft::route
