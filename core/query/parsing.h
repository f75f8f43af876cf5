// Private to core/query: the pieces parse_question() is assembled from.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "query/class_resolver.h"
#include "query/query.h"
#include "query/text_pattern.h"

namespace graft::query::detail {

// Throws Error(Unparseable) saying what was not understood.
[[noreturn]] void not_understood(const std::string& what);

// Letters and texts ("A. left", "B) right", "(C) back", or bare texts lettered
// in order). Throws Error(BadArgument) naming options[i] when one is empty or
// repeats a letter.
std::vector<Option> parse_options(const std::vector<std::string>& options);
// The turns listed in an option's text ("Turn Left, Turn Back"); nullopt when a
// part names no turn.
std::optional<std::vector<Turn>> turns_of(const std::string& text);
// "front-left", "front left", "Back" ... -> canonical name; "" when none.
std::string direction_of(const std::string& text);

// True when the text reads as a route-planning question (turn slots to fill,
// or navigation with "go forward" steps).
bool is_route_question(const std::vector<Token>& tokens);
// The route's roles. Throws Error(Unparseable) naming the missing part.
RouteRoles parse_route(const scene::Scene& scene, const std::string& text, const std::vector<Token>& tokens,
                       std::vector<std::string>& notes);

// Open "what / which" object questions (object_query.cpp); false when the
// question opens otherwise or names no object of the scene.
bool parse_object_query(const std::vector<Token>& tokens, const ClassResolver& resolver, ParsedQuestion& parsed);

}  // namespace graft::query::detail
