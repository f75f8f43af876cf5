// The words of a route, shared by the question parser (what a route question
// says) and the BEV (what the rendered route does): one turn and one facing
// rule, so a parsed route and a rendered one compare without translation.
#pragma once

namespace graft::route {

enum class Turn { Left, Right, Back };
const char* turn_name(Turn turn);  // "left" | "right" | "back"

// How the initial heading follows from the facing landmark: "facing the
// window" looks toward it; "with your back to the fridge" looks the opposite
// way. When the facing landmark is the start object itself, the heading is
// that object's inward normal (reversed for BackTo).
enum class FacingMode { Toward, BackTo };
const char* facing_mode_name(FacingMode mode);  // "toward" | "back_to", as requests spell it

}  // namespace graft::route
