// Private to core/query: a tokenizer and a small token-pattern matcher.
// std::regex is avoided on purpose: libstdc++'s backtracking executor recurses
// per character and can overflow the stack on long inputs; this matcher works
// on word tokens, with a fixed step budget, so any text ends in bounded time.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace graft::query::detail {

struct Token {
  std::string text;  // ASCII lower-cased; punctuation is a one-character token
  size_t begin = 0;  // byte offsets in the original text
  size_t end = 0;
  bool is_word() const;
};

// Words are runs of letters, digits and non-ASCII bytes, joined by inner
// apostrophes, hyphens ("front-left") and decimal points; the "(s)" of
// "window(s)" is dropped; typographic quotes, dashes and no-break spaces count as ASCII.
std::vector<Token> tokenize(const std::string& text);

struct Span {
  size_t begin = 0, end = 0;  // token indices, [begin, end)
  bool empty() const { return begin >= end; }
  size_t size() const { return end > begin ? end - begin : 0; }
};

struct Match {
  Span whole;
  std::map<std::string, Span> groups;  // captures and named alternatives
  const Span& operator[](const std::string& name) const { return groups.at(name); }
  bool has(const std::string& name) const { return groups.count(name) > 0; }
};

// Pattern elements, separated by spaces:
//   word | a|b          a literal token, or one of several
//   [next to|by|]       one of several token sequences; an empty one makes it optional
//   <name:a|b c>        the same, remembering which matched under `name`
//   $                   (inside [] or <>) the end of the text
//   {name} {name:N}     a capture of 1..N tokens (default 10), no punctuation
//   {name*}             a list capture of 1..60 tokens, commas allowed
//   ...                 any tokens (lazy)
// A pattern may match anywhere; captures are lazy, so each ends at the first
// place where the rest of the pattern matches.
class Pattern {
 public:
  explicit Pattern(const std::string& spec);
  std::optional<Match> find(const std::vector<Token>& tokens, size_t from = 0) const;

 private:
  struct Element {
    enum class Kind { Alternatives, Capture, Skip } kind = Kind::Alternatives;
    std::vector<std::vector<std::string>> alternatives;  // "$" = end of text
    std::string name;        // capture or named alternatives
    size_t max_tokens = 10;  // capture
    bool list = false;       // capture: commas allowed
  };
  struct Search;
  bool match_at(Search& search, size_t element, size_t position) const;

  std::vector<Element> elements_;
};

// Token texts of a span joined by single spaces.
std::string join(const std::vector<Token>& tokens, Span span);
// The span's original text, from its first token's start to its last token's end.
std::string original_text(const std::string& text, const std::vector<Token>& tokens, Span span);

}  // namespace graft::query::detail
