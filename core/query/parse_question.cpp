// Family recognition: each family has a few phrasings (the VSI-Bench template
// first, then paraphrases), tried from the most specific family to the most
// general one, so "how many square meters is this room" is a room size and not
// a count, and "where is the lamp" after "standing by ..., facing ..." is a
// relative direction and not a location question.
#include <algorithm>

#include "common/error.h"
#include "query/parsing.h"

namespace graft::query::detail {

void not_understood(const std::string& what) { throw Error(ErrorKind::Unparseable, what); }

namespace {

// Longer questions are not understood: no benchmark question comes near it.
constexpr size_t kMaxQuestionBytes = 4000;

struct Context {
  const std::vector<Token>& tokens;
  const ClassResolver& resolver;

  Mention mention(Span span) const { return resolver.mention(span); }
};

std::optional<Match> first_match(const std::vector<Pattern>& patterns, const std::vector<Token>& tokens,
                                 size_t from = 0) {
  for (const auto& pattern : patterns) {
    if (auto match = pattern.find(tokens, from)) return match;
  }
  return std::nullopt;
}

bool has_word(const std::vector<Token>& tokens, size_t from, std::initializer_list<const char*> words) {
  for (size_t i = from; i < tokens.size(); ++i) {
    for (const char* word : words) {
      if (tokens[i].text == word) return true;
    }
  }
  return false;
}

std::string group_text(const Context& context, const Match& match, const std::string& name) {
  return join(context.tokens, match[name]);
}

// ---- appearance order ----

bool parse_appearance(const Context& context, ParsedQuestion& parsed) {
  static const std::vector<Pattern> patterns = {
      Pattern("appearance order ... : {cats*} [?|.|$]"),
      Pattern("order of [first|first-time|] appearance ... : {cats*} [?|.|$]"),
      Pattern("[order|sort|rank|list] ... by [their|the|] [first|first-time] appearance ... : {cats*} [?|.|$]"),
      Pattern("[what|which] order [do|does|did|will|would] {cats*} [first|] [appear|show up|become visible]"),
      Pattern("appearance order of [the|these|] {cats*} [in the video|in this video|?|.|$]"),
  };
  const auto match = first_match(patterns, context.tokens);
  if (!match) return false;
  parsed.family = Family::ObjAppearanceOrder;
  parsed.categories = context.resolver.mentions((*match)["cats"]);
  if (parsed.categories.size() < 2) {
    not_understood("appearance order: found " + std::to_string(parsed.categories.size()) +
                   " categories to order in '" + group_text(context, *match, "cats") + "', need at least 2");
  }
  return true;
}

// ---- relative direction ----

// `worded`: whether the wording named the variant (else the options decide).
bool parse_direction(const Context& context, ParsedQuestion& parsed, bool& worded) {
  static const Pattern observer(
      "[standing|stand|stood|positioned|located|sitting|sit|am|i'm|be] "
      "[by|at|next to|beside|near|in front of|on|close to] {standing} "
      "[and|, and|,|while|, while|] [facing|face|looking at|looking toward|looking towards|facing toward|"
      "facing towards|i face|i'm facing|i am facing|and face|turned toward|turned towards] {facing} "
      "[,|and|, and|;|.|?|is|where|which|then|$]");
  static const std::vector<Pattern> queried = {
      Pattern("[is|are|would|will] {target} [be|] [to|on|at|in|relative|located|positioned|placed|in front|behind|"
              "left|right]"),
      Pattern("[where|where's] [is|are|] {target} [?|.|,|$|relative|located|from|with|positioned]"),
      Pattern("which [direction|side|quadrant|way] [is|are] {target} [in|on|to|at|?|$|from|relative]"),
  };
  const auto place = observer.find(context.tokens);
  if (!place) return false;
  const Span facing = (*place)["facing"];
  const auto asked = first_match(queried, context.tokens, facing.end);
  if (!asked) {
    not_understood("relative direction: found where you stand and face, but not which object is asked about "
                   "(expected e.g. 'is the lamp to my left or right?')");
  }
  parsed.standing = context.mention((*place)["standing"]);
  parsed.facing = context.mention(facing);
  parsed.target = context.mention((*asked)["target"]);

  // The wording names the variant; options decide when the wording does not.
  const size_t tail = (*asked)["target"].end;
  const auto& tokens = context.tokens;
  bool hard = has_word(tokens, tail, {"front-left", "front-right", "back-left", "back-right", "quadrant", "quadrants"});
  for (size_t i = tail; i + 1 < tokens.size() && !hard; ++i) {
    hard = (tokens[i].text == "front" || tokens[i].text == "back") &&
           (tokens[i + 1].text == "left" || tokens[i + 1].text == "right");
  }
  worded = true;
  if (hard) {
    parsed.family = Family::ObjectRelDirectionHard;
  } else if (has_word(tokens, tail, {"back", "behind", "135"})) {
    parsed.family = Family::ObjectRelDirectionMedium;
  } else if (has_word(tokens, tail, {"left"}) && has_word(tokens, tail, {"right"})) {
    parsed.family = Family::ObjectRelDirectionEasy;
  } else {
    parsed.family = Family::ObjectRelDirectionHard;
    worded = false;
  }
  return true;
}

// Settles an unworded relative-direction variant from the option labels.
void direction_variant_from_options(ParsedQuestion& parsed) {
  bool quadrant = false, back = false;
  for (const auto& option : parsed.options) {
    quadrant = quadrant || option.direction.find('-') != std::string::npos;
    back = back || option.direction == "back" || option.direction == "front";
  }
  if (quadrant) {
    parsed.family = Family::ObjectRelDirectionHard;
  } else if (back) {
    parsed.family = Family::ObjectRelDirectionMedium;
  } else if (!parsed.options.empty()) {
    parsed.family = Family::ObjectRelDirectionEasy;
  }
}

// ---- relative distance ----

bool parse_rel_distance(const Context& context, ParsedQuestion& parsed, const std::vector<Option>& options) {
  static const std::vector<Pattern> patterns = {
      Pattern("which ... <ext:closest|nearest|closer|nearer|farthest|furthest|farther|further> "
              "[to|from|away from|] {anchor} [?|.|,|:|$|(|in|among|of]"),
  };
  // Where the candidates are written: "(a, b, c)" or "which of a, b or c" before
  // the extremum, or "...: a, b or c" after the anchor; else the options.
  static const Pattern parenthesised("( {cands*} )");
  static const Pattern listed("which of [the|these|those|] {cands*} [is|are|would be|lies|sits]");
  static const Pattern after_colon(": {cands*} [?|.|$]");
  const auto match = first_match(patterns, context.tokens);
  if (!match) return false;
  parsed.family = Family::ObjectRelDistance;
  const std::string extremum = group_text(context, *match, "ext");
  parsed.extremum = (extremum == "closest" || extremum == "nearest" || extremum == "closer" || extremum == "nearer")
                        ? Extremum::Closest
                        : Extremum::Farthest;
  parsed.anchor = context.mention((*match)["anchor"]);
  const size_t before = (*match)["ext"].begin;
  auto in_brackets = parenthesised.find(context.tokens);
  if (in_brackets && in_brackets->whole.end > before) in_brackets.reset();
  auto in_words = in_brackets ? std::nullopt : listed.find(context.tokens);
  if (in_words && in_words->whole.end > before) in_words.reset();
  auto after_anchor = (in_brackets || in_words) ? std::nullopt : after_colon.find(context.tokens, (*match)["anchor"].end);
  if (in_brackets || in_words || after_anchor) {
    const Match& list = in_brackets ? *in_brackets : in_words ? *in_words : *after_anchor;
    parsed.candidates = context.resolver.mentions(list["cands"]);
  } else {
    for (const auto& option : options) parsed.candidates.push_back(context.resolver.mention_of(option.text));
    if (!parsed.candidates.empty()) parsed.notes.push_back("the candidates are the options' objects");
  }
  if (parsed.candidates.empty()) {
    not_understood("relative distance: no candidate objects to compare (give them in parentheses, "
                   "as 'which of the a, b or c', or as options)");
  }
  return true;
}

// ---- absolute distance ----

bool parse_abs_distance(const Context& context, ParsedQuestion& parsed) {
  static const std::string end = " [?|.|,|(|in|measured|$]";
  static const std::vector<Pattern> patterns = {
      Pattern("distance between {a} and {b}" + end),
      Pattern("distance from {a} to {b}" + end),
      Pattern("how far [apart|away|] [is|are] {a} [from|and|to] {b} [apart|away|from each other|]" + end),
      Pattern("how far {a} is from {b}" + end),
  };
  const auto match = first_match(patterns, context.tokens);
  if (!match) return false;
  parsed.family = Family::ObjectAbsDistance;
  parsed.pair = {context.mention((*match)["a"]), context.mention((*match)["b"])};
  return true;
}

// ---- room size and object size ----

// "this room", "the combined space": the whole scene, even when its one room
// is labelled "room" (VSI-Bench scenes are).
bool is_whole_space(const Mention& mention) {
  static const std::vector<std::string> spaces = {"room", "space", "combined space", "apartment", "house",
                                                  "floor", "scene", "whole room", "entire room"};
  const std::string folded = scene::ClassVocabulary::fold_spelling(mention.head);
  return std::find(spaces.begin(), spaces.end(), folded) != spaces.end();
}

bool parse_size(const Context& context, ParsedQuestion& parsed) {
  static const std::string end = " [?|.|,|(|in|measured|$]";
  static const std::vector<Pattern> room_only = {
      Pattern("how many square [meters|metres|meter|metre|feet|foot|m] ... [room|space|apartment]"),
      Pattern("[room size|room's size|room area|square footage] [?|.|,|(|of|in|$]"),
  };
  static const std::vector<Pattern> measured = {
      Pattern("longest [dimension|side|edge|extent] ... of {x}" + end),
      Pattern("[size|area|floor area|floor space|dimensions|dimension|footprint] of {x}" + end),
      Pattern("how [big|large|long] [is|are] {x}" + end),
      Pattern("how many [centimeters|centimetres|cm|meters|metres] [long|big|large|] [is|are] {x}" + end),
  };
  if (first_match(room_only, context.tokens)) {
    parsed.family = Family::RoomSizeEstimation;
    return true;
  }
  const auto match = first_match(measured, context.tokens);
  if (!match) return false;
  Mention measured_thing = context.mention((*match)["x"]);
  if (is_whole_space(measured_thing)) {
    parsed.family = Family::RoomSizeEstimation;
  } else if (!measured_thing.room_id.empty()) {
    parsed.family = Family::RoomSizeEstimation;
    parsed.room = std::move(measured_thing);
  } else {
    parsed.family = Family::ObjectSizeEstimation;
    parsed.target = std::move(measured_thing);
  }
  return true;
}

// ---- counting ----

bool parse_counting(const Context& context, ParsedQuestion& parsed) {
  static const std::vector<Pattern> patterns = {
      Pattern("how many {x} [are|is|do|does|can be|can you|can i|can we|could be|could you|exist|exists|were|"
              "was|there|in|on|inside|appear|"
              "would|will|have|?|.|,|$]"),
      Pattern("count [the|all the|all of the|all|every|] {x} [in|on|inside|that|which|there|?|.|,|$]"),
      Pattern("number of {x} [in|on|inside|is|are|that|there|?|.|,|$]"),
  };
  static const Pattern scope("[are|is|were|was|exist|can be found|do you see|] [there|] {scope:14} [?|.|,|$]");
  const auto match = first_match(patterns, context.tokens);
  if (!match) return false;
  parsed.family = Family::ObjectCounting;
  parsed.target = context.mention((*match)["x"]);
  const size_t after = (*match)["x"].end;
  if (const auto where = scope.find(context.tokens, after); where && where->whole.begin == after) {
    context.resolver.qualify(*parsed.target, (*where)["scope"]);
  }
  return true;
}

// ---- visual attribute (ScanQA style) ----

std::string attribute_name(const std::string& word) {
  if (word == "colour" || word == "colors" || word == "colours") return "color";
  if (word == "materials") return "material";
  if (word == "shapes") return "shape";
  return word;
}

bool parse_attribute(const Context& context, ParsedQuestion& parsed) {
  static const std::string attribute = "<attr:color|colour|colors|colours|material|materials|shape|shapes|"
                                       "pattern|texture|style|brand|design|finish>";
  static const std::string end = " [?|.|,|$]";
  static const std::vector<Pattern> patterns = {
      Pattern("[what|which] " + attribute + " [is|are|was|were] {x}" + end),
      Pattern("[what|which] " + attribute + " [does|do] {x} [have|has]" + end),
      Pattern("[what|which] " + attribute + " {x} [is|are|was|were] [it|they|this|that|there]" + end),
      Pattern("what [is|are|'s] the " + attribute + " of {x}" + end),
      Pattern("what's the " + attribute + " of {x}" + end),
      Pattern("what [does|do] {x} look like" + end),
      Pattern("what [is|are] {x} made [of|from|out of]" + end),
      Pattern("describe [the appearance of|how|] {x} [looks|look|]" + end),
      Pattern("what <attr:kind|type|sort> of {x} [is|are|do|does|can|?|.|$]"),
  };
  // "What color table is on the left side of the cabinet?": the object is
  // named between the attribute and the verb, its qualifier after the verb.
  static const Pattern named_then_qualified("[what|which] " + attribute +
                                            " {x} [is|are|was|were|sits|stands|hangs] {where:14}" + end);
  if (const auto match = named_then_qualified.find(context.tokens)) {
    Mention target = context.mention((*match)["x"]);
    if (context.resolver.qualify(target, (*match)["where"])) {
      parsed.family = Family::VisualAttribute;
      parsed.attribute = attribute_name(group_text(context, *match, "attr"));
      parsed.target = std::move(target);
      return true;
    }
  }
  for (const auto& pattern : patterns) {
    const auto match = pattern.find(context.tokens);
    if (!match) continue;
    parsed.family = Family::VisualAttribute;
    parsed.target = context.mention((*match)["x"]);
    if (match->has("attr")) {
      parsed.attribute = attribute_name(group_text(context, *match, "attr"));
    } else {
      parsed.attribute = has_word(context.tokens, match->whole.begin, {"made"}) ? "material" : "appearance";
    }
    return true;
  }
  return false;
}

// ---- object location (ScanQA style) ----

bool parse_location(const Context& context, ParsedQuestion& parsed) {
  static const std::string end = " [?|.|,|$|located|placed|situated|positioned|kept|found]";
  static const std::vector<Pattern> patterns = {
      Pattern("where [is|are|was|were|'s] {x}" + end),
      Pattern("where's {x}" + end),
      Pattern("where can [i|you|one|we] find {x}" + end),
      Pattern("in [which|what] [room|part of the room|area|corner|part] [is|are|can i find] {x}" + end),
  };
  const auto match = first_match(patterns, context.tokens);
  if (!match) return false;
  parsed.family = Family::ObjectLocation;
  parsed.target = context.mention((*match)["x"]);
  return true;
}

void attach_option_roles(const ClassResolver& resolver, ParsedQuestion& parsed) {
  for (auto& option : parsed.options) {
    switch (parsed.family) {
      case Family::RoutePlanning: {
        auto turns = turns_of(option.text);
        if (!turns) {
          parsed.notes.push_back(std::string("option ") + option.letter + " '" + option.text +
                                 "' is not a list of turns");
          break;
        }
        option.turns = std::move(*turns);
        if (static_cast<int>(option.turns.size()) != parsed.route->turns_to_fill) {
          parsed.notes.push_back(std::string("option ") + option.letter + " lists " +
                                 std::to_string(option.turns.size()) + " turns for " +
                                 std::to_string(parsed.route->turns_to_fill) + " slots");
        }
        break;
      }
      case Family::ObjAppearanceOrder: {
        const std::vector<Token> tokens = tokenize(option.text);
        for (size_t begin = 0, i = 0; i <= tokens.size(); ++i) {
          if (i < tokens.size() && tokens[i].text != "," && tokens[i].text != ";") continue;
          if (i > begin) option.objects.push_back(resolver.mention_of(original_text(option.text, tokens, Span{begin, i})));
          begin = i + 1;
        }
        break;
      }
      case Family::ObjectRelDistance:
        option.objects.push_back(resolver.mention_of(option.text));
        break;
      case Family::ObjectRelDirectionHard:
      case Family::ObjectRelDirectionMedium:
      case Family::ObjectRelDirectionEasy:
        option.direction = direction_of(option.text);
        break;
      default:
        break;
    }
  }
}

}  // namespace
}  // namespace graft::query::detail

namespace graft::query {

ParsedQuestion parse_question(const std::string& question, const std::vector<std::string>& options,
                              const scene::Scene& scene) {
  using namespace detail;
  const std::vector<Token> tokens = tokenize(question);
  if (tokens.empty()) throw Error(ErrorKind::BadArgument, "question is empty");
  ParsedQuestion parsed;
  parsed.question = question;
  parsed.options = parse_options(options);
  if (question.size() > kMaxQuestionBytes) {
    not_understood("question is " + std::to_string(question.size()) + " bytes long; questions longer than " +
                   std::to_string(kMaxQuestionBytes) + " bytes are not understood");
  }
  const ClassResolver resolver(scene, question, tokens);
  const Context context{tokens, resolver};

  bool direction_worded = true;
  if (is_route_question(tokens)) {
    parsed.family = Family::RoutePlanning;
    parsed.route = parse_route(scene, question, tokens, parsed.notes);
  } else if (parse_direction(context, parsed, direction_worded)) {
    attach_option_roles(resolver, parsed);
    if (!direction_worded) {
      direction_variant_from_options(parsed);
      parsed.notes.push_back("the wording names no direction set: the variant follows the options "
                             "(quadrants when there are none)");
    }
    return parsed;
  } else if (!parse_appearance(context, parsed) && !parse_rel_distance(context, parsed, parsed.options) &&
             !parse_abs_distance(context, parsed) && !parse_size(context, parsed) &&
             !parse_counting(context, parsed) && !parse_attribute(context, parsed) &&
             !parse_location(context, parsed) && !parse_object_query(tokens, resolver, parsed)) {
    not_understood(
        "question not understood: it matches none of the known forms (counting, absolute or relative distance, "
        "object or room size, relative direction, route planning, appearance order, what an object looks like, "
        "where an object is, what or which object a question names), e.g. 'How many chairs are in this room?'");
  }
  attach_option_roles(resolver, parsed);
  return parsed;
}

}  // namespace graft::query
