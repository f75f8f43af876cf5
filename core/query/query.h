// Question understanding: recognises which question family a text belongs to
// (the eight VSI-Bench tasks, with relative direction in its three wordings,
// plus ScanQA-style visual-attribute and location questions) and extracts its
// roles, each resolved against the classes of one scene.
//
// Class resolution rules (Mention), tried in order on the object words of a
// phrase (leading determiners dropped, qualifiers such as "on the shelf" split
// off into `relation` + `reference`):
//   1. exact:     Scene::resolve_class_keys(words) (folded spelling, plurals);
//   2. synonym:   the same call matched through the vocabulary's synonyms;
//   3. room:      the words name a room of the scene ("the kitchen");
//   4. suffix:    the longest scene class name (or synonym alias) that ends the
//                 words, e.g. "kitchen counter" -> "counter", "electric fan" ->
//                 "fan" (English noun phrases end in their head noun, so a
//                 class inside but not at the end, "tv" in "tv stand", is no match);
//   5. head_noun: the last word equals the last word of exactly one scene
//                 class (or alias), e.g. "paper disposal bin" -> "trash bin";
//                 several such classes leave it unresolved, listed in `ambiguous`.
// An unresolved mention is not an error here: the caller decides (a count of an
// absent class is 0; route landmarks absent from the scene are estimated).
//
// Instances: a resolved mention lists the distinct instances it may name
// (boxes within 1 cm of each other count once: some sources repeat a box).
// Several are narrowed to one only by a qualifier that decides it from the
// geometry: "closest to" / "farthest from" a uniquely named object, a contact
// or nearness relation ("on", "under", "next to", "near", "with a mirror on
// top") to one whose nearest instance is clearly nearer than the next, or "in"
// a named room holding exactly one. Words the graph does not hold ("the white
// chair") narrow nothing.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/route_vocabulary.h"
#include "scene/scene.h"

namespace graft::query {

enum class Family {
  ObjectCounting,
  ObjectAbsDistance,
  ObjectSizeEstimation,
  RoomSizeEstimation,
  ObjectRelDistance,
  ObjectRelDirectionHard,
  ObjectRelDirectionMedium,
  ObjectRelDirectionEasy,
  RoutePlanning,
  ObjAppearanceOrder,
  VisualAttribute,
  ObjectLocation,
  ObjectQuery,
};
// The VSI-Bench question_type spelling ("object_counting", ...), and
// "visual_attribute" / "object_location" / "object_query" for the open families.
const char* family_name(Family family);

enum class MatchRule { None, Exact, Synonym, Suffix, HeadNoun, Room };
const char* match_rule_name(MatchRule rule);

// One object named in the question.
struct Mention {
  std::string phrase;      // as written in the question, e.g. "the trophies on the open shelving"
  std::string head;        // the object words, lower case: "trophies"
  std::string class_name;  // what resolved ("counter" for "kitchen counter"); pass it to the tools
  std::vector<std::string> class_keys;  // the scene class keys it names; empty = unresolved
  MatchRule match = MatchRule::None;
  std::string room_id;                  // set when the words name a room of the scene
  std::vector<std::string> ambiguous;   // classes sharing the head noun, when several did
  std::string relation;                 // qualifier: on, near, next_to, behind, under, in, with, ...
  std::shared_ptr<const Mention> reference;  // the qualifier's object ("the open shelving")
  std::vector<std::string> instance_ids;     // the distinct instances it may name (after narrowing)
  std::string picked_by;                     // the qualifier that narrowed several to one, if any

  bool resolved() const { return !class_keys.empty(); }
};

using route::FacingMode;
using route::Turn;

struct RouteStep {
  enum class Kind { Forward, Turn, FillTurn };
  Kind kind = Kind::Forward;
  std::string text;          // the step as written
  Mention landmark;          // Forward: where to go
  bool past = false;         // Forward: "go forward until past the column"
  std::optional<Turn> turn;  // Turn: the turn the question states
};

struct RouteRoles {
  Mention start;
  Mention facing;
  FacingMode facing_mode = FacingMode::Toward;
  // The facing landmark is the start object itself ("at the sofa, facing the
  // sofa", or "the wall behind the sofa"): the heading is its inward normal.
  bool facing_is_start = false;
  Mention goal;
  std::vector<RouteStep> steps;
  int turns_to_fill = 0;  // the [please fill in] slots, in order
};

enum class Extremum { Closest, Farthest };

// One multiple-choice option, "A. left" -> letter 'A', text "left".
struct Option {
  char letter = 'A';
  std::string text;
  std::vector<Turn> turns;       // route planning: the option's turn list
  std::vector<Mention> objects;  // appearance order: categories; relative distance: the candidate
  std::string direction;         // relative direction: front-left ... back, left, right
};

struct ParsedQuestion {
  Family family = Family::ObjectCounting;
  std::string question;  // as given

  // Roles; which ones are set depends on the family.
  std::optional<Mention> target;   // counting, size, visual attribute, location; direction: queried object
  std::vector<Mention> pair;       // absolute distance: the two objects
  std::optional<Mention> anchor;   // relative distance
  std::vector<Mention> candidates; // relative distance
  Extremum extremum = Extremum::Closest;
  std::optional<Mention> standing, facing;  // relative direction
  std::optional<Mention> room;     // room size when a room is named ("the kitchen")
  std::optional<RouteRoles> route;
  std::vector<Mention> categories; // appearance order, object query: in the question's order
  std::string attribute;           // visual attribute: color, material, shape, ...

  std::vector<Option> options;
  std::vector<std::string> notes;  // how ambiguities were settled, for the evidence

  // Every role mention (top level, not qualifier references), in question order.
  std::vector<const Mention*> mentions() const;
};

// The most options a question may have: one per letter, A-Z.
constexpr std::size_t kMaxOptions = 26;

// Parses a question against a scene (which must have been indexed).
// Throws Error(BadArgument) for an empty question or malformed options (the
// message names "question" or "options[i]"), Error(Unparseable) when the
// text matches no question form or a form lacks a part (the message says which).
ParsedQuestion parse_question(const std::string& question, const std::vector<std::string>& options,
                              const scene::Scene& scene);

}  // namespace graft::query
