// The JSON form of a parsed question (shown in API evidence).
#include "wire/wire.h"

namespace graft::wire {
namespace {

using query::Mention;
using query::RouteRoles;
using query::RouteStep;

nlohmann::json mentions_json(const std::vector<Mention>& mentions) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& mention : mentions) list.push_back(to_json(mention));
  return list;
}

nlohmann::json route_json(const RouteRoles& route) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& step : route.steps) {
    nlohmann::json json = {{"text", step.text}};
    switch (step.kind) {
      case RouteStep::Kind::Forward:
        json["kind"] = "forward";
        json["landmark"] = to_json(step.landmark);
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
  return {{"start", to_json(route.start)},
          {"facing", to_json(route.facing)},
          {"facing_mode", route::facing_mode_name(route.facing_mode)},
          {"facing_is_start", route.facing_is_start},
          {"goal", to_json(route.goal)},
          {"steps", steps},
          {"turns_to_fill", route.turns_to_fill}};
}

}  // namespace

nlohmann::json to_json(const Mention& m) {
  nlohmann::json json = {{"phrase", m.phrase},
                         {"head", m.head},
                         {"resolved", m.resolved()},
                         {"class", m.resolved() ? nlohmann::json(m.class_name) : nlohmann::json(nullptr)},
                         {"class_keys", m.class_keys},
                         {"match", query::match_rule_name(m.match)}};
  if (!m.room_id.empty()) json["room_id"] = m.room_id;
  if (!m.ambiguous.empty()) json["ambiguous"] = m.ambiguous;
  if (m.resolved()) json["instance_ids"] = m.instance_ids;
  if (!m.picked_by.empty()) json["picked_by"] = m.picked_by;
  if (m.reference) {
    json["relation"] = m.relation;
    json["reference"] = to_json(*m.reference);
  }
  return json;
}

nlohmann::json to_json(const query::ParsedQuestion& q) {
  nlohmann::json roles = nlohmann::json::object();
  if (q.standing) roles["standing"] = to_json(*q.standing);
  if (q.facing) roles["facing"] = to_json(*q.facing);
  if (q.anchor) {
    roles["anchor"] = to_json(*q.anchor);
    roles["candidates"] = mentions_json(q.candidates);
    roles["extremum"] = q.extremum == query::Extremum::Closest ? "closest" : "farthest";
  }
  if (!q.pair.empty()) roles["objects"] = mentions_json(q.pair);
  if (q.target) roles["target"] = to_json(*q.target);
  if (q.room) roles["room"] = to_json(*q.room);
  if (!q.categories.empty()) roles["categories"] = mentions_json(q.categories);
  if (!q.attribute.empty()) roles["attribute"] = q.attribute;
  if (q.route) roles["route"] = route_json(*q.route);

  nlohmann::json option_list = nlohmann::json::array();
  for (const auto& option : q.options) {
    nlohmann::json json = {{"letter", std::string(1, option.letter)}, {"text", option.text}};
    if (!option.turns.empty()) {
      nlohmann::json turns = nlohmann::json::array();
      for (query::Turn turn : option.turns) turns.push_back(route::turn_name(turn));
      json["turns"] = turns;
    }
    if (!option.objects.empty()) json["objects"] = mentions_json(option.objects);
    if (!option.direction.empty()) json["direction"] = option.direction;
    option_list.push_back(std::move(json));
  }
  return {{"family", query::family_name(q.family)}, {"roles", roles}, {"options", option_list}, {"notes", q.notes}};
}

}  // namespace graft::wire
