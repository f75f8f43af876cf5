#include "answer/module_call.h"

#include <algorithm>

#include "bev/bev.h"
#include "ego/ego.h"
#include "tools/tools.h"

namespace graft::answer::detail {
namespace {

using nlohmann::json;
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
  throw Error(ErrorKind::Unprocessable,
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
      return {"count", {{"class", name_of(*q.target)}}};
    case Family::ObjectSizeEstimation:
      if (!q.target) lacks("an object to measure", Module::Tools);
      return {"size", {{"class", instance_name_of(*q.target)}}};
    case Family::ObjectAbsDistance:
      if (q.pair.size() != 2) lacks("two objects", Module::Tools);
      return {"distance", {{"class_a", instance_name_of(q.pair[0])}, {"class_b", instance_name_of(q.pair[1])}}};
    case Family::RoomSizeEstimation: {
      json args = json::object();
      if (q.room && !q.room->room_id.empty()) args["room_id"] = q.room->room_id;
      return {"room", args};
    }
    case Family::ObjectRelDistance: {
      if (!q.anchor || q.candidates.empty()) lacks("an anchor and candidates", Module::Tools);
      std::vector<std::string> candidates;
      for (const Mention& m : q.candidates) candidates.push_back(name_of(m));
      return {"proximity", {{"anchor", instance_name_of(*q.anchor)}, {"candidates", candidates}}};
    }
    default: {
      // Ablation (a tools-only run of a non-metric question): the sizes and
      // pairwise distances of what the question names, via proximity.
      const auto names = mentioned_classes(q);
      if (names.size() < 2) lacks("two objects", Module::Tools);
      return {"proximity",
              {{"anchor", names.front()},
               {"candidates", std::vector<std::string>(names.begin() + 1, names.end())}}};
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
    return {"bev_route",
            {{"start", instance_name_of(r.start)},
             // The start object as its own facing landmark: the BEV takes its normal.
             {"facing", instance_name_of(r.facing_is_start ? r.start : r.facing)},
             {"facing_mode", route::facing_mode_name(r.facing_mode)},
             {"waypoints", waypoints},
             {"target", instance_name_of(r.goal)},
             {"width", s.bev.canvas.width},
             {"height", s.bev.canvas.height}}};
  }
  if (q.standing && q.facing && q.target) {
    const std::vector<std::string> classes = {name_of(*q.standing), name_of(*q.facing), name_of(*q.target)};
    return {"bev_relative_direction",
            {{"standing", instance_name_of(*q.standing)},
             {"facing", instance_name_of(*q.facing)},
             {"target", instance_name_of(*q.target)},
             {"classes", classes},
             {"width", s.bev.canvas.width},
             {"height", s.bev.canvas.height}}};
  }
  // Ablation: a heading-aligned view of what the question names, standing at
  // the first object and facing the second.
  const auto names = mentioned_classes(q);
  if (names.size() < 2) lacks("two objects", Module::Bev);
  return {"bev_relative_direction",
          {{"standing", names[0]},
           {"facing", names[1]},
           {"target", names.back()},
           {"classes", names},
           {"width", s.bev.canvas.width},
           {"height", s.bev.canvas.height}}};
}

ModuleCall ego_call(const query::ParsedQuestion& q, const std::optional<int>& k,
                    const Settings& s) {
  if (q.family == Family::ObjAppearanceOrder) {
    std::vector<std::string> classes;
    for (const Mention& m : q.categories) classes.push_back(name_of(m));
    if (classes.empty()) lacks("categories to order", Module::Ego);
    return {"appearance_order", {{"classes", classes}}};
  }
  std::vector<std::string> classes = mentioned_classes(q);
  if (classes.empty()) lacks("an object to look at", Module::Ego);
  return {"ego_frames", {{"classes", classes}, {"k", k.value_or(s.ego.k)}}};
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
