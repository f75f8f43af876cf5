// The names of families and match rules, and a parsed question's mentions.
#include "query/query.h"

namespace graft::query {

const char* family_name(Family family) {
  switch (family) {
    case Family::ObjectCounting: return "object_counting";
    case Family::ObjectAbsDistance: return "object_abs_distance";
    case Family::ObjectSizeEstimation: return "object_size_estimation";
    case Family::RoomSizeEstimation: return "room_size_estimation";
    case Family::ObjectRelDistance: return "object_rel_distance";
    case Family::ObjectRelDirectionHard: return "object_rel_direction_hard";
    case Family::ObjectRelDirectionMedium: return "object_rel_direction_medium";
    case Family::ObjectRelDirectionEasy: return "object_rel_direction_easy";
    case Family::RoutePlanning: return "route_planning";
    case Family::ObjAppearanceOrder: return "obj_appearance_order";
    case Family::VisualAttribute: return "visual_attribute";
    case Family::ObjectLocation: return "object_location";
    case Family::ObjectQuery: return "object_query";
  }
  return "unknown";
}

const char* match_rule_name(MatchRule rule) {
  switch (rule) {
    case MatchRule::None: return "none";
    case MatchRule::Exact: return "exact";
    case MatchRule::Synonym: return "synonym";
    case MatchRule::Suffix: return "suffix";
    case MatchRule::HeadNoun: return "head_noun";
    case MatchRule::Room: return "room";
  }
  return "none";
}

std::vector<const Mention*> ParsedQuestion::mentions() const {
  std::vector<const Mention*> all;
  for (const auto* mention : {&standing, &facing, &anchor}) {
    if (*mention) all.push_back(&**mention);
  }
  for (const auto& mention : candidates) all.push_back(&mention);
  for (const auto& mention : pair) all.push_back(&mention);
  if (target) all.push_back(&*target);
  if (room) all.push_back(&*room);
  for (const auto& mention : categories) all.push_back(&mention);
  if (route) {
    all.push_back(&route->start);
    all.push_back(&route->facing);
    for (const auto& step : route->steps) {
      if (step.kind == RouteStep::Kind::Forward) all.push_back(&step.landmark);
    }
    all.push_back(&route->goal);
  }
  return all;
}

}  // namespace graft::query
