#include <cctype>

#include "common/error.h"
#include "common/text.h"
#include "query/parsing.h"

namespace graft::query::detail {
namespace {

bool is_letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

}  // namespace

std::vector<Option> parse_options(const std::vector<std::string>& options) {
  if (options.size() > kMaxOptions) {
    throw Error(ErrorKind::BadArgument, "options: " + std::to_string(options.size()) + " given, at most " +
                                               std::to_string(kMaxOptions) + " (A-Z) are supported");
  }
  std::vector<Option> parsed;
  for (size_t i = 0; i < options.size(); ++i) {
    const std::string field = "options[" + std::to_string(i) + "]";
    const std::string text(text::trim(options[i]));
    if (text.empty()) throw Error(ErrorKind::BadArgument, field + " is empty");
    Option option;
    option.letter = static_cast<char>('A' + i);
    option.text = text;
    // "A. left", "A) left", "A: left" or "(A) left"; a bare text keeps its position's letter.
    const bool dotted = text.size() >= 2 && is_letter(text[0]) && (text[1] == '.' || text[1] == ')' || text[1] == ':');
    const bool bracketed = text.size() >= 3 && text[0] == '(' && is_letter(text[1]) && text[2] == ')';
    if (dotted || bracketed) {
      option.letter = static_cast<char>(std::toupper(static_cast<unsigned char>(text[dotted ? 0 : 1])));
      option.text = std::string(text::trim(std::string_view(text).substr(dotted ? 2 : 3)));
      if (option.text.empty()) {
        throw Error(ErrorKind::BadArgument, field + " '" + text + "' has a letter but no text");
      }
    }
    for (size_t k = 0; k < parsed.size(); ++k) {
      if (parsed[k].letter == option.letter) {
        throw Error(ErrorKind::BadArgument, field + " repeats the letter '" + std::string(1, option.letter) +
                                                   "' of options[" + std::to_string(k) + "]");
      }
    }
    parsed.push_back(std::move(option));
  }
  return parsed;
}

std::optional<std::vector<Turn>> turns_of(const std::string& text) {
  std::vector<Turn> turns;
  std::vector<Token> part;
  const std::vector<Token> tokens = tokenize(text);
  for (size_t i = 0; i <= tokens.size(); ++i) {
    const bool separator = i == tokens.size() || tokens[i].text == "," || tokens[i].text == ";" ||
                           tokens[i].text == "then" || tokens[i].text == "and";
    if (!separator) {
      part.push_back(tokens[i]);
      continue;
    }
    if (part.empty()) continue;
    std::optional<Turn> turn;
    for (const auto& token : part) {
      if (token.text == "left") turn = Turn::Left;
      if (token.text == "right") turn = Turn::Right;
      if (token.text == "back" || token.text == "around") turn = Turn::Back;
    }
    if (!turn) return std::nullopt;
    turns.push_back(*turn);
    part.clear();
  }
  if (turns.empty()) return std::nullopt;
  return turns;
}

std::string direction_of(const std::string& text) {
  std::string joined;
  for (const auto& token : tokenize(text)) {
    if (!token.is_word()) continue;
    if (!joined.empty()) joined.push_back('-');
    joined += token.text;
  }
  if (joined == "behind") return "back";
  for (const char* name : {"front-left", "front-right", "back-left", "back-right", "left", "right", "back", "front"}) {
    if (joined == name) return name;
  }
  return {};
}

}  // namespace graft::query::detail
