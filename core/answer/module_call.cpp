#include "answer/module_call.h"

#include <algorithm>

namespace graft::answer::detail {
namespace {

using query::Family;
using query::Mention;

// The name a module is given for a mention: the scene class it resolved to,
// else the words as written (absent route landmarks are estimated downstream).
std::string name_of(const Mention& mention) {
  return mention.resolved() && !mention.class_name.empty() ? mention.class_name : mention.head;
}

// The name for a role that is one object: the instance a qualifier picked
// among several ("the chair closest to the door"), else as name_of.
std::string instance_name_of(const Mention& mention) {
  return !mention.picked_by.empty() && mention.instance_ids.size() == 1 ? mention.instance_ids.front()
                                                                        : name_of(mention);
}

[[noreturn]] void lacks(const std::string& what, Module module) {
  throw Error(ErrorKind::Unparseable,
              std::string("the question does not name ") + what + " for the " + module_name(module) +
                  " module");
}

std::vector<std::string> mentioned_classes(const query::ParsedQuestion& q) {
  std::vector<std::string> names;
  for (const Mention* m : q.mentions()) {
    if (!m->resolved()) continue;
    const std::string name = name_of(*m);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

ModuleCall tools_call(const query::ParsedQuestion& q) {
  switch (q.family) {
    case Family::ObjectCounting:
      if (!q.target) lacks("a class to count", Module::Tools);
      return tools::CountCall{name_of(*q.target)};
    case Family::ObjectSizeEstimation:
      if (!q.target) lacks("an object to measure", Module::Tools);
      return tools::SizeCall{instance_name_of(*q.target), std::nullopt};
    case Family::ObjectAbsDistance:
      if (q.pair.size() != 2) lacks("two objects", Module::Tools);
      return tools::DistanceCall{instance_name_of(q.pair[0]), instance_name_of(q.pair[1])};
    case Family::RoomSizeEstimation: {
      tools::RoomCall call;
      if (q.room && !q.room->room_id.empty()) call.room_id = q.room->room_id;
      return call;
    }
    case Family::ObjectRelDistance: {
      if (!q.anchor || q.candidates.empty()) lacks("an anchor and candidates", Module::Tools);
      std::vector<std::string> candidates;
      for (const Mention& m : q.candidates) candidates.push_back(name_of(m));
      return tools::ProximityCall{instance_name_of(*q.anchor), candidates};
    }
    default: {
      // Ablation (a tools-only run of a non-metric question): the sizes and
      // pairwise distances of what the question names, via proximity.
      const auto names = mentioned_classes(q);
      if (names.size() < 2) lacks("two objects", Module::Tools);
      return tools::ProximityCall{names.front(), std::vector<std::string>(names.begin() + 1, names.end())};
    }
  }
}

ModuleCall bev_call(const query::ParsedQuestion& q, const Settings& s) {
  if (q.family == Family::RoutePlanning) {
    if (!q.route) lacks("a route", Module::Bev);
    const auto& r = *q.route;
    std::vector<std::string> waypoints;
    for (const auto& step : r.steps) {
      if (step.kind == query::RouteStep::Kind::Forward) waypoints.push_back(instance_name_of(step.landmark));
    }
    // The last forward step is the goal itself.
    if (!waypoints.empty()) waypoints.pop_back();
    RouteCall call;
    call.request.start = instance_name_of(r.start);
    // The start object as its own facing landmark: the BEV takes its normal.
    call.request.facing = instance_name_of(r.facing_is_start ? r.start : r.facing);
    call.request.facing_mode = r.facing_mode;
    call.request.waypoints = waypoints;
    call.request.target = instance_name_of(r.goal);
    call.request.width = s.bev.canvas.width;
    call.request.height = s.bev.canvas.height;
    return call;
  }
  RelativeDirectionCall call;
  call.request.width = s.bev.canvas.width;
  call.request.height = s.bev.canvas.height;
  if (q.standing && q.facing && q.target) {
    call.request.standing = instance_name_of(*q.standing);
    call.request.facing = instance_name_of(*q.facing);
    call.request.target = instance_name_of(*q.target);
    call.request.classes = {name_of(*q.standing), name_of(*q.facing), name_of(*q.target)};
    return call;
  }
  // Ablation: a heading-aligned view of what the question names, standing at
  // the first object and facing the second.
  const auto names = mentioned_classes(q);
  if (names.size() < 2) lacks("two objects", Module::Bev);
  call.request.standing = names[0];
  call.request.facing = names[1];
  call.request.target = names.back();
  call.request.classes = names;
  return call;
}

ModuleCall ego_call(const query::ParsedQuestion& q, const std::optional<int>& k,
                    const Settings& s) {
  if (q.family == Family::ObjAppearanceOrder) {
    std::vector<std::string> classes;
    for (const Mention& m : q.categories) classes.push_back(name_of(m));
    if (classes.empty()) lacks("categories to order", Module::Ego);
    return AppearanceOrderCall{classes, s.ego};
  }
  std::vector<std::string> classes = mentioned_classes(q);
  if (classes.empty()) lacks("an object to look at", Module::Ego);
  EgoFramesCall call{classes, {}, s.ego};
  call.params.k = k.value_or(s.ego.k);
  return call;
}

}  // namespace

ModuleCall call_for(const query::ParsedQuestion& q, Module module, const Settings& settings,
                    const std::optional<int>& k) {
  switch (module) {
    case Module::Tools: return tools_call(q);
    case Module::Bev: return bev_call(q, settings);
    case Module::Ego: return ego_call(q, k, settings);
    default: break;
  }
  throw Error(ErrorKind::Internal, "no module call for this method");
}

}  // namespace graft::answer::detail
