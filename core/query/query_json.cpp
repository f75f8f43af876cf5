// Names and the JSON form of a parsed question (shown in API evidence).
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

nlohmann::json Mention::to_json() const {
  nlohmann::json json = {{"phrase", phrase},
                         {"head", head},
                         {"resolved", resolved()},
                         {"class", resolved() ? nlohmann::json(class_name) : nlohmann::json(nullptr)},
                         {"class_keys", class_keys},
                         {"match", match_rule_name(match)}};
  if (!room_id.empty()) json["room_id"] = room_id;
  if (!ambiguous.empty()) json["ambiguous"] = ambiguous;
  if (resolved()) json["instance_ids"] = instance_ids;
  if (!picked_by.empty()) json["picked_by"] = picked_by;
  if (reference) {
    json["relation"] = relation;
    json["reference"] = reference->to_json();
  }
  return json;
}

namespace {

nlohmann::json mentions_json(const std::vector<Mention>& mentions) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& mention : mentions) list.push_back(mention.to_json());
  return list;
}

nlohmann::json route_json(const RouteRoles& route) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& step : route.steps) {
    nlohmann::json json = {{"text", step.text}};
    switch (step.kind) {
      case RouteStep::Kind::Forward:
        json["kind"] = "forward";
        json["landmark"] = step.landmark.to_json();
        json["past"] = step.past;
        break;
      case RouteStep::Kind::Turn:
        json["kind"] = "turn";
        json["turn"] = route::turn_name(*step.turn);
        break;
      case RouteStep::Kind::FillTurn:
        json["kind"] = "fill_turn";
        break;
    }
    steps.push_back(std::move(json));
  }
  return {{"start", route.start.to_json()},
          {"facing", route.facing.to_json()},
          {"facing_mode", route::facing_mode_name(route.facing_mode)},
          {"facing_is_start", route.facing_is_start},
          {"goal", route.goal.to_json()},
          {"steps", steps},
          {"turns_to_fill", route.turns_to_fill}};
}

}  // namespace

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

nlohmann::json ParsedQuestion::to_json() const {
  nlohmann::json roles = nlohmann::json::object();
  if (standing) roles["standing"] = standing->to_json();
  if (facing) roles["facing"] = facing->to_json();
  if (anchor) {
    roles["anchor"] = anchor->to_json();
    roles["candidates"] = mentions_json(candidates);
    roles["extremum"] = extremum == Extremum::Closest ? "closest" : "farthest";
  }
  if (!pair.empty()) roles["objects"] = mentions_json(pair);
  if (target) roles["target"] = target->to_json();
  if (room) roles["room"] = room->to_json();
  if (!categories.empty()) roles["categories"] = mentions_json(categories);
  if (!attribute.empty()) roles["attribute"] = attribute;
  if (route) roles["route"] = route_json(*route);

  nlohmann::json option_list = nlohmann::json::array();
  for (const auto& option : options) {
    nlohmann::json json = {{"letter", std::string(1, option.letter)}, {"text", option.text}};
    if (!option.turns.empty()) {
      nlohmann::json turns = nlohmann::json::array();
      for (Turn turn : option.turns) turns.push_back(route::turn_name(turn));
      json["turns"] = turns;
    }
    if (!option.objects.empty()) json["objects"] = mentions_json(option.objects);
    if (!option.direction.empty()) json["direction"] = option.direction;
    option_list.push_back(std::move(json));
  }
  return {{"family", family_name(family)}, {"roles", roles}, {"options", option_list}, {"notes", notes}};
}

}  // namespace graft::query
