// Whether the geometry determines the answer: the rules backbone answers only
// when every role of the question names an object the graph holds, one
// instance where the answer depends on which one, and a route's heading comes
// from two distinct objects or a normal the scene gives.
#include <algorithm>

#include "answer/module_call.h"

namespace graft::answer::detail {
namespace {

using query::Family;
using query::Mention;

std::string quoted(const std::string& text) { return "'" + text + "'"; }

std::string joined(const std::vector<std::string>& items) {
  std::string list;
  for (const auto& item : items) list += (list.empty() ? "" : ", ") + item;
  return list;
}

// A reason the role's phrase names no class of the graph; empty when it does.
std::string unresolved_class(const std::string& role, const Mention& m) {
  if (m.resolved()) return "";
  const std::string named = role + " " + quoted(m.phrase);
  if (!m.room_id.empty()) return named + " names a room, not an object";
  if (!m.ambiguous.empty()) return named + " could be any of the classes " + joined(m.ambiguous);
  return named + " is not in the scene graph";
}

// Also requires one instance: the answer depends on which one is meant.
std::string not_one_instance(const std::string& role, const Mention& m) {
  if (std::string why = unresolved_class(role, m); !why.empty()) return why;
  if (m.instance_ids.size() == 1) return "";
  return role + " " + quoted(m.phrase) + " matches " + std::to_string(m.instance_ids.size()) +
         " instances of '" + m.class_name + "' (" + joined(m.instance_ids) +
         ") and nothing in the question tells them apart";
}

// The first non-empty reason.
std::string first_of(std::initializer_list<std::string> reasons) {
  for (const auto& reason : reasons) {
    if (!reason.empty()) return reason;
  }
  return "";
}

std::string route_reason(const query::RouteRoles& r, const scene::Scene& scene) {
  if (std::string why = not_one_instance("start", r.start); !why.empty()) return why;
  if (r.facing_is_start) {
    const scene::ObjectNode& start = scene.get_object(r.start.instance_ids.front());
    if (!start.normal_given) {
      return "heading: facing " + quoted(r.facing.phrase) + " at the start object " + quoted(r.start.phrase) +
             " takes its surface normal, which the scene does not give (it was estimated at import)";
    }
  } else if (std::string why = not_one_instance("facing", r.facing); !why.empty()) {
    return why;
  }
  for (size_t i = 0; i < r.steps.size(); ++i) {
    if (r.steps[i].kind != query::RouteStep::Kind::Forward) continue;
    const std::string role = "step " + quoted(r.steps[i].text) + ": landmark";
    if (std::string why = not_one_instance(role, r.steps[i].landmark); !why.empty()) return why;
  }
  return not_one_instance("goal", r.goal);
}

}  // namespace

std::string undetermined(const query::ParsedQuestion& q, const scene::Scene& scene) {
  switch (q.family) {
    case Family::ObjectCounting: {
      if (!q.target) return "counting: no class to count";
      if (std::string why = unresolved_class("target", *q.target); !why.empty()) return why;
      if (q.target->reference) {
        return "target " + quoted(q.target->phrase) + ": the count covers every instance, not only those " +
               q.target->relation + " " + quoted(q.target->reference->phrase);
      }
      return "";
    }
    case Family::ObjectSizeEstimation:
      return q.target ? not_one_instance("target", *q.target) : "size: no object to measure";
    case Family::ObjectAbsDistance:
      if (q.pair.size() != 2) return "distance: not two objects";
      return first_of({not_one_instance("first object", q.pair[0]), not_one_instance("second object", q.pair[1])});
    case Family::RoomSizeEstimation:
      if (q.room && q.room->room_id.empty()) return "room " + quoted(q.room->phrase) + " is not a room of the scene";
      return "";
    case Family::ObjectRelDistance: {
      if (!q.anchor) return "relative distance: no anchor";
      if (std::string why = not_one_instance("anchor", *q.anchor); !why.empty()) return why;
      // A candidate is a class: the distance is to its nearest instance.
      for (const auto& c : q.candidates) {
        if (std::string why = unresolved_class("candidate", c); !why.empty()) return why;
      }
      return "";
    }
    case Family::ObjectRelDirectionHard:
    case Family::ObjectRelDirectionMedium:
    case Family::ObjectRelDirectionEasy:
      if (!q.standing || !q.facing || !q.target) return "relative direction: a role is missing";
      return first_of({not_one_instance("standing", *q.standing), not_one_instance("facing", *q.facing),
                       not_one_instance("target", *q.target)});
    case Family::RoutePlanning: return q.route ? route_reason(*q.route, scene) : "route: no route";
    case Family::ObjAppearanceOrder:
      // A category first appears with whichever of its instances is seen first.
      for (const auto& c : q.categories) {
        if (std::string why = unresolved_class("category", c); !why.empty()) return why;
      }
      return "";
    case Family::VisualAttribute:
    case Family::ObjectLocation:
    case Family::ObjectQuery: return "";  // rules_answer gives the reason
  }
  return "";
}

}  // namespace graft::answer::detail
