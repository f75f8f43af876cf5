// Internal to graft_bev: resolving named objects and route landmarks to instances.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace graft::bev::detail {

// The one object a role names: an object id, or a class whose instances all
// sit at one position. VSI-Bench asks relative direction only about classes
// with one instance, yet its meta repeats some boxes verbatim (scene0207_02
// lists its one printer twice), so coinciding duplicates resolve to the first.
// Unknown class: 404 (the scene's classes); several distinct instances: 400
// listing their ids; empty name: 400 naming the field.
const scene::ObjectNode& resolve_single(const scene::Scene& scene, const std::string& field,
                                        const std::string& name);

// Every instance a landmark may mean: the object with that id, or the class's
// instances; empty when the graph has neither (the landmark is then estimated).
std::vector<const scene::ObjectNode*> landmark_candidates(const scene::Scene& scene,
                                                          const std::string& name);

// Signed angle in degrees, counter-clockwise positive, (-180, 180], turning
// from direction `from` to direction `to` on the floor plane.
double signed_turn_deg(const geometry::Vec2& from, const geometry::Vec2& to);

// A route counts as coherent when it is short and never doubles back: the
// choice minimises the total walked length plus kDetourPenaltyM for each leg
// that reverses the previous one (a turn of at least kTurnBackDeg) and for
// each leg that goes nowhere (to an instance within kStationaryM).
constexpr double kDetourPenaltyM = 3.0;
constexpr double kStationaryM = 0.05;

struct RouteChoice {
  std::vector<const scene::ObjectNode*> chosen;  // one per candidate list
  double cost = 0.0;                             // metres, as minimised
};
// Exact minimum over every combination (dynamic programming over consecutive
// pairs, since a turn depends on three consecutive points). Lists must be
// non-empty. The work grows with the cube of the list sizes, so a list longer
// than kMaxCandidates keeps the instances nearest the closest short lists
// before and after it (a route passes close to its neighbouring landmarks).
constexpr size_t kMaxCandidates = 64;
RouteChoice choose_route_instances(const std::vector<std::vector<const scene::ObjectNode*>>& candidates);

}  // namespace graft::bev::detail
