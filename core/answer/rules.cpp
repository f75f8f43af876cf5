// The rules backbone: the answer the evidence determines, and nothing else.
// It also holds what a model is told and how its reply is read, since both
// follow the same per-family answer formats.
#include <cmath>
#include <cstdio>

#include "answer/module_call.h"

namespace graft::answer::detail {
namespace {

using query::Family;

const Answer kNoAnswer;  // std::monostate

std::string format_number(double value, const char* unit) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %s", value, unit);
  return text;
}

std::string option_text(const query::ParsedQuestion& q, char letter) {
  for (const auto& o : q.options) {
    if (o.letter == letter) return std::string(1, letter) + ". " + o.text;
  }
  return std::string(1, letter);
}

Answer letter(const query::ParsedQuestion& q, char chosen, std::string& text) {
  text = option_text(q, chosen);
  return OptionLetter{std::string(1, chosen)};
}

bool same_class(const query::Mention& a, const query::Mention& b) {
  return a.resolved() && b.resolved() && a.class_keys == b.class_keys;
}

// The option naming the candidate the proximity tool chose.
Answer rel_distance_answer(const query::ParsedQuestion& q, const tools::ProximityResult& proximity,
                           std::string& text, std::string& why_not) {
  const std::string& chosen = q.extremum == query::Extremum::Closest ? proximity.nearest : proximity.farthest;
  const query::Mention* candidate = nullptr;
  for (const auto& m : q.candidates) {
    const std::string name = m.resolved() && !m.class_name.empty() ? m.class_name : m.head;
    if (name == chosen) candidate = &m;
  }
  if (!candidate) {
    why_not = "the tool's choice '" + chosen + "' is none of the question's candidates";
    return kNoAnswer;
  }
  for (const auto& o : q.options) {
    if (!o.objects.empty() && same_class(o.objects.front(), *candidate)) return letter(q, o.letter, text);
  }
  why_not = "no option names '" + chosen + "'";
  return kNoAnswer;
}

Answer direction_answer(const query::ParsedQuestion& q, const bev::RelativeDirectionResult& bev, std::string& text,
                        std::string& why_not) {
  const std::string& direction = q.family == Family::ObjectRelDirectionHard     ? bev.reading.hard
                                 : q.family == Family::ObjectRelDirectionMedium ? bev.reading.medium
                                                                                : bev.reading.easy;
  for (const auto& o : q.options) {
    if (o.direction == direction) return letter(q, o.letter, text);
  }
  why_not = "no option says '" + direction + "'";
  return kNoAnswer;
}

// Maps the question's [please fill in] slots onto the BEV's turns: a slot
// before the j-th "go forward" is the turn made before leg j, which is the
// BEV's turns[j] (turns[0] at the start, turns[i] at waypoint i).
Answer route_answer(const query::ParsedQuestion& q, const bev::RouteResult& bev, std::string& text,
                    std::string& why_not) {
  // Two distinct objects or the start object's normal set the heading; the
  // fallbacks (away from the scene's centroid, the world's y axis) are guesses.
  if (bev.heading_source != bev::HeadingSource::StartToFacing && bev.heading_source != bev::HeadingSource::StartNormal) {
    why_not = "heading: the initial heading is a fallback (" +
              bev::heading_source_name(bev.heading_source, bev.heading_reversed) + "), not set by the scene";
    return kNoAnswer;
  }
  for (const auto& step : bev.steps) {
    if (step.estimated) {
      why_not = "landmark '" + step.name + "' is not in the scene graph; its position is estimated";
      return kNoAnswer;
    }
  }
  std::vector<route::Turn> filled;
  size_t legs = 0;
  for (const auto& step : q.route->steps) {
    if (step.kind == query::RouteStep::Kind::Forward) ++legs;
    if (step.kind != query::RouteStep::Kind::FillTurn) continue;
    if (legs >= bev.turns.size()) {
      why_not = "a turn to fill comes after the last leg of the route";
      return kNoAnswer;
    }
    filled.push_back(bev.turns[legs].turn);
  }
  for (const auto& o : q.options) {
    if (o.turns == filled) return letter(q, o.letter, text);
  }
  std::string sequence;
  for (const auto turn : filled) sequence += (sequence.empty() ? "" : ", ") + std::string(route::turn_name(turn));
  why_not = "no option lists the turns " + sequence;
  return kNoAnswer;
}

Answer appearance_answer(const query::ParsedQuestion& q, const ego::AppearanceOrder& appearance, std::string& text,
                         std::string& why_not) {
  if (appearance.has_ties || !appearance.never_seen.empty()) {
    why_not = "some categories are never seen or first seen in the same frame";
    return kNoAnswer;
  }
  std::vector<std::string> order;  // the classes as asked, by first appearance
  for (const auto& c : appearance.classes) order.push_back(c.query);
  // Categories are passed to the module as their resolved class names.
  auto position_of = [&](const query::Mention& m) -> int {
    for (size_t i = 0; i < q.categories.size(); ++i) {
      if (same_class(q.categories[i], m)) {
        const std::string name = q.categories[i].class_name.empty() ? q.categories[i].head
                                                                    : q.categories[i].class_name;
        for (size_t k = 0; k < order.size(); ++k) {
          if (order[k] == name) return static_cast<int>(k);
        }
      }
    }
    return -1;
  };
  for (const auto& o : q.options) {
    if (o.objects.size() != order.size()) continue;
    bool same = true;
    for (size_t i = 0; i < o.objects.size(); ++i) same = same && position_of(o.objects[i]) == int(i);
    if (same) return letter(q, o.letter, text);
  }
  why_not = "no option lists the observed order";
  return kNoAnswer;
}

}  // namespace

Answer rules_answer(const query::ParsedQuestion& q, const Evidence& evidence, std::string& text,
                    std::string& why_not) {
  if (evidence.module != route_family(q.family)) {
    why_not = std::string("the ") + module_name(evidence.module) + " evidence does not determine a " +
              query::family_name(q.family) + " answer";
    return kNoAnswer;
  }
  // The result of the call made (a model's routing call may not be the one the family needs).
  auto wrong_call = [&]() -> Answer {
    why_not = std::string("the '") + call_name(evidence.call) + "' evidence does not determine a " +
              query::family_name(q.family) + " answer";
    return kNoAnswer;
  };
  switch (q.family) {
    case Family::ObjectCounting: {
      const auto* counted = evidence.tool<tools::CountResult>();
      if (!counted || counted->classes.empty()) return wrong_call();
      const int count = counted->classes.front().count;
      text = std::to_string(count);
      return count;
    }
    case Family::ObjectSizeEstimation: {
      const auto* size = evidence.tool<tools::SizeResult>();
      if (!size) return wrong_call();
      const double cm = size->longest * 100.0;
      text = format_number(cm, "cm");
      return cm;
    }
    case Family::ObjectAbsDistance: {
      const auto* distance = evidence.tool<tools::DistanceResult>();
      if (!distance) return wrong_call();
      text = format_number(distance->distance, "m");
      return distance->distance;
    }
    case Family::RoomSizeEstimation: {
      const auto* room = evidence.tool<tools::RoomResult>();
      if (!room) return wrong_call();
      text = format_number(room->total_floor_area, "m²");
      return room->total_floor_area;
    }
    case Family::ObjectRelDistance: {
      const auto* proximity = evidence.tool<tools::ProximityResult>();
      return proximity ? rel_distance_answer(q, *proximity, text, why_not) : wrong_call();
    }
    case Family::ObjectRelDirectionHard:
    case Family::ObjectRelDirectionMedium:
    case Family::ObjectRelDirectionEasy: {
      const auto* direction = evidence.as<bev::RelativeDirectionResult>();
      return direction ? direction_answer(q, *direction, text, why_not) : wrong_call();
    }
    case Family::RoutePlanning: {
      const auto* route = evidence.as<bev::RouteResult>();
      return route && q.route ? route_answer(q, *route, text, why_not) : wrong_call();
    }
    case Family::ObjAppearanceOrder: {
      const auto* order = evidence.as<ego::AppearanceOrder>();
      return order ? appearance_answer(q, *order, text, why_not) : wrong_call();
    }
    case Family::VisualAttribute:
    case Family::ObjectLocation:
    case Family::ObjectQuery:
      why_not = "what an object looks like or where it is must be read from the frames by a model";
      return kNoAnswer;
  }
  return kNoAnswer;
}

namespace {

const char* answer_format(const query::ParsedQuestion& q) {
  if (!q.options.empty()) return "Answer with the letter of one option only.";
  switch (q.family) {
    case Family::ObjectCounting: return "Answer with a single integer only.";
    case Family::ObjectSizeEstimation: return "Answer with a single number in centimetres only.";
    case Family::ObjectAbsDistance: return "Answer with a single number in metres only.";
    case Family::RoomSizeEstimation: return "Answer with a single number in square metres only.";
    default: return "Answer in a few words.";
  }
}

}  // namespace

std::string model_instruction(const query::ParsedQuestion& q, const scene::Scene& scene, const Evidence& evidence,
                              const ModelFormats& formats) {
  std::string text = evidence_text(scene, evidence, formats);
  if (!text.empty() && text.back() != '\n') text += "\n";
  text += "\nQuestion: " + q.question + "\n";
  if (!q.options.empty()) {
    text += "Options:\n";
    for (const auto& o : q.options) text += std::string(1, o.letter) + ". " + o.text + "\n";
  }
  return text + answer_format(q);
}

Answer normalise_reply(const query::ParsedQuestion& q, const std::string& reply) {
  if (!q.options.empty()) {
    std::vector<std::string> options;
    for (const auto& o : q.options) options.push_back(std::string(1, o.letter) + ". " + o.text);
    const auto choice = normalize_choice(reply, options);
    return choice ? Answer(OptionLetter{*choice}) : kNoAnswer;
  }
  switch (q.family) {
    case Family::ObjectCounting:
    case Family::ObjectSizeEstimation:
    case Family::ObjectAbsDistance:
    case Family::RoomSizeEstimation: {
      const auto number = normalize_number(reply);
      return number ? Answer(*number) : kNoAnswer;
    }
    default: return reply.empty() ? kNoAnswer : Answer(reply);
  }
}

}  // namespace graft::answer::detail
