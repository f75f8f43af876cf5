#include "query/text_pattern.h"

#include <cctype>

#include "common/error.h"

namespace graft::query::detail {
namespace {

bool is_word_char(unsigned char c) { return c >= 0x80 || std::isalnum(c); }

// The character at `i`, with typographic UTF-8 punctuation read as its ASCII
// twin so "don’t" and "don't" tokenize alike. `length` is its byte length.
unsigned char char_at(const std::string& text, size_t i, size_t& length) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  length = 1;
  if (byte(i) == 0xC2 && i + 1 < text.size() && byte(i + 1) == 0xA0) {  // no-break space
    length = 2;
    return ' ';
  }
  if (byte(i) == 0xE2 && i + 2 < text.size() && byte(i + 1) == 0x80) {
    const unsigned char third = byte(i + 2);
    length = 3;
    if (third == 0x98 || third == 0x99) return '\'';
    if (third == 0x9C || third == 0x9D) return '"';
    if (third == 0x93 || third == 0x94) return '-';
    if (third == 0xA6) return '.';
    length = 1;
  }
  return byte(i);
}

}  // namespace

bool Token::is_word() const {
  return !text.empty() && is_word_char(static_cast<unsigned char>(text[0]));
}

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < text.size()) {
    size_t length = 1;
    const unsigned char c = char_at(text, i, length);
    if (c <= 0x20 || c == 0x7F) {
      i += length;
      continue;
    }
    if (is_word_char(c)) {
      Token word;
      word.begin = i;
      while (i < text.size()) {
        const unsigned char w = char_at(text, i, length);
        if (is_word_char(w)) {
          word.text.push_back(static_cast<char>(std::tolower(w)));
          i += length;
          continue;
        }
        size_t next_length = 1;
        const bool next_is_word =
            i + length < text.size() && is_word_char(char_at(text, i + length, next_length));
        const bool joins = (w == '\'' || w == '-') ||
                           (w == '.' && std::isdigit(static_cast<unsigned char>(word.text.back())) &&
                            i + length < text.size() &&
                            std::isdigit(static_cast<unsigned char>(text[i + length])));
        if (!joins || !next_is_word) break;
        word.text.push_back(static_cast<char>(w));
        i += length;
      }
      word.end = i;
      tokens.push_back(std::move(word));
      continue;
    }
    // "window(s)" is the VSI-Bench way of writing "one or more windows": the
    // word stays singular, since gluing the "s" on breaks "tv(s)" or "shoes(s)".
    if (c == '(' && !tokens.empty() && tokens.back().end == i && tokens.back().is_word() &&
        i + 2 < text.size() && std::tolower(static_cast<unsigned char>(text[i + 1])) == 's' &&
        text[i + 2] == ')') {
      tokens.back().end = i + 3;
      i += 3;
      continue;
    }
    tokens.push_back(Token{std::string(1, static_cast<char>(c)), i, i + length});
    i += length;
  }
  return tokens;
}

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : text) {
    if (c == separator) {
      parts.push_back(part);
      part.clear();
    } else {
      part.push_back(c);
    }
  }
  parts.push_back(part);
  return parts;
}

std::vector<std::string> words_of(const std::string& text) {
  std::vector<std::string> words;
  for (auto& word : split(text, ' ')) {
    if (!word.empty()) words.push_back(word);
  }
  return words;
}

[[noreturn]] void bad_spec(const std::string& spec, const std::string& why) {
  throw Error(ErrorKind::Internal, "query pattern '" + spec + "': " + why);
}

}  // namespace

Pattern::Pattern(const std::string& spec) {
  size_t i = 0;
  while (i < spec.size()) {
    if (spec[i] == ' ') {
      ++i;
      continue;
    }
    Element element;
    const char open = spec[i];
    if (open == '[' || open == '<' || open == '{') {
      const char close = open == '[' ? ']' : open == '<' ? '>' : '}';
      const size_t end = spec.find(close, i);
      if (end == std::string::npos) bad_spec(spec, std::string("unclosed '") + open + "'");
      std::string body = spec.substr(i + 1, end - i - 1);
      i = end + 1;
      if (open == '{') {
        element.kind = Element::Kind::Capture;
        if (!body.empty() && body.back() == '*') {
          element.list = true;
          element.max_tokens = 60;
          body.pop_back();
        }
        const size_t colon = body.find(':');
        if (colon != std::string::npos) {
          element.max_tokens = std::stoul(body.substr(colon + 1));
          body = body.substr(0, colon);
        }
        element.name = body;
      } else {
        if (open == '<') {
          const size_t colon = body.find(':');
          if (colon == std::string::npos) bad_spec(spec, "named alternatives need 'name:'");
          element.name = body.substr(0, colon);
          body = body.substr(colon + 1);
        }
        for (const auto& alternative : split(body, '|')) element.alternatives.push_back(words_of(alternative));
      }
    } else {
      const size_t end = spec.find(' ', i);
      const std::string word = spec.substr(i, end == std::string::npos ? std::string::npos : end - i);
      i = end == std::string::npos ? spec.size() : end;
      if (word == "...") {
        element.kind = Element::Kind::Skip;
      } else {
        for (const auto& alternative : split(word, '|')) element.alternatives.push_back({alternative});
      }
    }
    elements_.push_back(std::move(element));
  }
}

// Bounds the work of one find(): patterns have a handful of elements, so real
// questions need a few thousand steps; adversarial text just stops matching.
constexpr size_t kStepBudget = 200000;

struct Pattern::Search {
  const std::vector<Token>& tokens;
  Match match;
  size_t budget = kStepBudget;
};

bool Pattern::match_at(Search& search, size_t index, size_t position) const {
  if (search.budget == 0) return false;
  --search.budget;
  if (index == elements_.size()) {
    search.match.whole.end = position;
    return true;
  }
  const Element& element = elements_[index];
  const std::vector<Token>& tokens = search.tokens;
  switch (element.kind) {
    case Element::Kind::Alternatives:
      for (const auto& alternative : element.alternatives) {
        const bool end_of_text = alternative.size() == 1 && alternative[0] == "$";
        size_t length = alternative.size();
        if (end_of_text) {
          if (position != tokens.size()) continue;
          length = 0;
        } else {
          if (position + length > tokens.size()) continue;
          bool equal = true;
          for (size_t k = 0; k < length && equal; ++k) equal = tokens[position + k].text == alternative[k];
          if (!equal) continue;
        }
        if (!element.name.empty()) search.match.groups[element.name] = Span{position, position + length};
        if (match_at(search, index + 1, position + length)) return true;
      }
      if (!element.name.empty()) search.match.groups.erase(element.name);
      return false;
    case Element::Kind::Capture:
      for (size_t length = 1; length <= element.max_tokens && position + length <= tokens.size(); ++length) {
        const Token& last = tokens[position + length - 1];
        if (!last.is_word() && !(element.list && last.text == ",")) break;
        search.match.groups[element.name] = Span{position, position + length};
        if (match_at(search, index + 1, position + length)) return true;
      }
      search.match.groups.erase(element.name);
      return false;
    case Element::Kind::Skip:
      for (size_t next = position; next <= tokens.size(); ++next) {
        if (match_at(search, index + 1, next)) return true;
        if (search.budget == 0) return false;
      }
      return false;
  }
  return false;
}

std::optional<Match> Pattern::find(const std::vector<Token>& tokens, size_t from) const {
  Search search{tokens, Match{}, kStepBudget};
  for (size_t start = from; start <= tokens.size() && search.budget > 0; ++start) {
    search.match = Match{};
    search.match.whole.begin = start;
    if (match_at(search, 0, start)) return search.match;
  }
  return std::nullopt;
}

std::string join(const std::vector<Token>& tokens, Span span) {
  std::string joined;
  for (size_t i = span.begin; i < span.end && i < tokens.size(); ++i) {
    if (!joined.empty()) joined.push_back(' ');
    joined += tokens[i].text;
  }
  return joined;
}

std::string original_text(const std::string& text, const std::vector<Token>& tokens, Span span) {
  if (span.empty() || span.end > tokens.size()) return {};
  const size_t begin = tokens[span.begin].begin;
  return text.substr(begin, tokens[span.end - 1].end - begin);
}

}  // namespace graft::query::detail
