// Route planning questions are written by people, so the header ("beginning at
// the sofa and facing the wall behind the sofa", "with your back to the
// fridge") and the steps ("Go forward until past the column") are read with
// several phrasings, and landmarks keep their qualifiers for estimation.
#include <algorithm>

#include "common/error.h"
#include "query/parsing.h"

namespace graft::query::detail {
namespace {

bool one_of(const std::string& word, std::initializer_list<const char*> words) {
  return std::any_of(words.begin(), words.end(), [&](const char* w) { return word == w; });
}

bool is_digits(const std::string& word) {
  return !word.empty() && std::all_of(word.begin(), word.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A "[please fill in]" slot starting at `i`: returns one past its ']' or 0.
size_t slot_end(const std::vector<Token>& tokens, size_t i) {
  if (tokens[i].text != "[") return 0;
  bool names_slot = false;
  for (size_t k = i + 1; k < tokens.size() && k <= i + 8; ++k) {
    if (tokens[k].text == "]") return names_slot ? k + 1 : 0;
    names_slot = names_slot || tokens[k].text == "fill" || tokens[k].text == "blank";
  }
  return 0;
}

bool is_forward_at(const std::vector<Token>& tokens, size_t i) {
  return i + 1 < tokens.size() &&
         one_of(tokens[i].text, {"go", "walk", "move", "head", "continue", "proceed", "keep", "drive"}) &&
         one_of(tokens[i + 1].text, {"forward", "forwards", "straight", "ahead"});
}

bool is_turn_at(const std::vector<Token>& tokens, size_t i) {
  return i + 1 < tokens.size() && tokens[i].text == "turn" &&
         one_of(tokens[i + 1].text, {"left", "right", "back", "around"});
}

// The note in parentheses ("for each [please fill in], choose 'turn back' ...")
// repeats slot and turn words, so parenthesised text is left out of the route.
// Brackets are paired in one pass with a stack; an unclosed '(' stays as text.
std::vector<Token> without_parentheses(const std::vector<Token>& tokens) {
  std::vector<size_t> closing(tokens.size(), 0);  // for a '(' its matching ')', else 0
  std::vector<size_t> open;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].text == "(") open.push_back(i);
    if (tokens[i].text == ")" && !open.empty()) {
      closing[open.back()] = i;
      open.pop_back();
    }
  }
  std::vector<Token> kept;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (closing[i] != 0) {
      i = closing[i];
      continue;
    }
    kept.push_back(tokens[i]);
  }
  return kept;
}

const std::string kStartAt =
    "<verb:beginning|starting|begin|begins|start|starts|standing|stand|located|positioned|placed> "
    "[at|by|near|next to|beside|from|in front of|on]";
const std::string kHeaderEnd = "[.|,|;|and|$|you|then]";

struct HeaderForm {
  Pattern pattern;
  bool back_to;  // the facing landmark is behind the robot
};

const std::vector<HeaderForm>& header_forms() {
  static const std::vector<HeaderForm> forms = {
      {Pattern(kStartAt + " {start:12} [,|and|, and|while|] with [your|my|its|his|her|the robot's] back "
                          "[to|towards|toward|against|facing] {facing:12} " + kHeaderEnd),
       true},
      {Pattern(kStartAt + " {start:12} [,|and|, and|while|] [facing|looking|turned|turning] away from "
                          "{facing:12} " + kHeaderEnd),
       true},
      {Pattern(kStartAt + " {start:12} [,|and|, and|while|, while|] [facing|and facing|looking at|looking toward|"
                          "looking towards|facing toward|facing towards|oriented toward|oriented towards|face] "
                          "{facing:12} " + kHeaderEnd),
       false},
  };
  return forms;
}

const std::vector<Pattern>& goal_forms() {
  static const std::vector<Pattern> forms = {
      Pattern("[navigate|navigating|go|get|walk|travel|head|move|return|drive] [to|towards|toward|over to] "
              "{goal:16} [.|,|;|$|and|from|you]"),
      Pattern("[destination is|destination :|goal is|target is|reach|find] {goal:16} [.|,|;|$|and|you]"),
  };
  return forms;
}

}  // namespace

bool is_route_question(const std::vector<Token>& tokens) {
  bool navigates = false, forward = false;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (slot_end(tokens, i)) return true;
    forward = forward || is_forward_at(tokens, i);
    navigates = navigates || tokens[i].text == "navigate" || tokens[i].text == "robot";
  }
  return navigates && forward;
}

RouteRoles parse_route(const scene::Scene& scene, const std::string& text, const std::vector<Token>& all_tokens,
                       std::vector<std::string>& notes) {
  const std::vector<Token> tokens = without_parentheses(all_tokens);
  const ClassResolver resolver(scene, text, tokens);

  size_t first_step = tokens.size();
  for (size_t i = 0; i < tokens.size() && first_step == tokens.size(); ++i) {
    if (slot_end(tokens, i) || is_forward_at(tokens, i) || is_turn_at(tokens, i)) first_step = i;
  }
  const std::vector<Token> header(tokens.begin(), tokens.begin() + static_cast<std::ptrdiff_t>(first_step));

  RouteRoles route;
  bool found_start = false;
  for (const auto& form : header_forms()) {
    const auto match = form.pattern.find(header);
    if (!match) continue;
    route.start = resolver.mention((*match)["start"]);
    route.facing = resolver.mention((*match)["facing"]);
    found_start = true;
    if (form.back_to) {
      route.facing_mode = FacingMode::BackTo;
      route.facing_is_start = resolver.same_object(route.facing, route.start);
    } else if (resolver.same_object(route.facing, route.start)) {
      route.facing_is_start = true;
    } else if (route.facing.relation == "behind" && route.facing.reference &&
               resolver.same_object(*route.facing.reference, route.start)) {
      // Standing at the sofa, what lies behind the sofa is straight across it:
      // the same heading as facing the sofa itself.
      route.facing_is_start = true;
      notes.push_back("facing '" + route.facing.phrase +
                      "' lies behind the start object, so the heading is the start object's inward normal");
    }
    break;
  }
  if (!found_start) {
    not_understood(
        "route planning: could not find where the robot starts and what it faces (expected e.g. "
        "'beginning at the sofa and facing the tv' or 'beginning at the fridge, with your back to the fridge')");
  }

  bool found_goal = false;
  for (const auto& form : goal_forms()) {
    if (const auto match = form.find(header)) {
      route.goal = resolver.mention((*match)["goal"]);
      found_goal = true;
      break;
    }
  }

  for (size_t i = first_step; i < tokens.size();) {
    RouteStep step;
    if (const size_t end = slot_end(tokens, i)) {
      step.kind = RouteStep::Kind::FillTurn;
      step.text = original_text(text, tokens, Span{i, end});
      route.steps.push_back(step);
      ++route.turns_to_fill;
      i = end;
      continue;
    }
    if (is_turn_at(tokens, i)) {
      step.kind = RouteStep::Kind::Turn;
      step.turn = turns_of(tokens[i + 1].text)->front();
      step.text = original_text(text, tokens, Span{i, i + 2});
      route.steps.push_back(step);
      i += 2;
      continue;
    }
    if (!is_forward_at(tokens, i)) {
      ++i;  // step numbers, "then", "and"
      continue;
    }
    const size_t verb = i;
    i += 2;
    while (i < tokens.size() &&
           one_of(tokens[i].text, {"until", "till", "to", "towards", "toward", "up", "you", "reach", "reaching",
                                   "get", "arrive", "at", "past", "beyond", "pass", "passing", "are"})) {
      step.past = step.past || one_of(tokens[i].text, {"past", "beyond", "pass", "passing"});
      ++i;
    }
    const size_t landmark_begin = i;
    while (i < tokens.size() && i - landmark_begin < 16 && tokens[i].is_word() &&
           !one_of(tokens[i].text, {"then", "you"}) &&
           !(is_digits(tokens[i].text) && i + 1 < tokens.size() && tokens[i + 1].text == ".") &&
           !(tokens[i].text == "and" && i + 1 < tokens.size() &&
             (tokens[i + 1].text == "then" || tokens[i + 1].text == "turn"))) {
      ++i;
    }
    if (i == landmark_begin) {
      not_understood("route planning: step '" + original_text(text, tokens, Span{verb, i}) +
                     "' names no landmark to go forward to");
    }
    step.kind = RouteStep::Kind::Forward;
    step.landmark = resolver.mention(Span{landmark_begin, i});
    step.text = original_text(text, tokens, Span{verb, i});
    route.steps.push_back(step);
  }

  if (route.turns_to_fill == 0) {
    not_understood("route planning: no '[please fill in]' turn to fill in the steps");
  }
  const auto last_forward = std::find_if(route.steps.rbegin(), route.steps.rend(),
                                         [](const RouteStep& s) { return s.kind == RouteStep::Kind::Forward; });
  if (last_forward == route.steps.rend()) {
    not_understood("route planning: no 'go forward until ...' step");
  }
  if (!found_goal) {
    route.goal = last_forward->landmark;
    notes.push_back("no 'navigate to ...' in the question: the goal is the last step's landmark");
  }
  return route;
}

}  // namespace graft::query::detail
