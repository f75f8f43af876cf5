// Turning a model's free-text reply into the benchmark's answer format. The
// rules prefer an explicit answer over incidental mentions and give up
// (nullopt) rather than guess when the reply names no single option.
//
// Replies and options are untrusted text of any length, so everything here is
// a single forward scan (no std::regex: libstdc++'s executor recurses per
// character and overflows the stack on a few tens of kilobytes), substring
// search is Knuth-Morris-Pratt, and numbers are read with std::from_chars,
// which reports out-of-range values instead of throwing.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "answer/answer.h"
#include "common/text.h"

namespace graft::answer {
namespace {

struct Option {
  char letter;       // upper case
  std::string text;  // lower case, trimmed
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }
bool is_letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
char upper(char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); }

size_t skip_spaces(const std::string& s, size_t i) {
  while (i < s.size() && is_space(s[i])) ++i;
  return i;
}

// True when s[from..] holds no line break: the single-line tails that the
// lettered forms below accept.
bool single_line_from(const std::string& s, size_t from) {
  return s.find_first_of("\r\n", from) == std::string::npos;
}

// "A. left", "(b) right", "C: back": the letter and the text after its mark.
std::vector<Option> parse_options(const std::vector<std::string>& options) {
  std::vector<Option> parsed;
  for (size_t i = 0; i < options.size(); ++i) {
    const std::string& text = options[i];
    size_t at = skip_spaces(text, 0);
    if (at < text.size() && text[at] == '(') ++at;
    const bool lettered = at + 1 < text.size() && is_letter(text[at]) &&
                          std::string(".):").find(text[at + 1]) != std::string::npos;
    const size_t rest = lettered ? skip_spaces(text, at + 2) : 0;
    if (lettered && single_line_from(text, rest)) {
      parsed.push_back({upper(text[at]), lower(std::string(text::trim(std::string_view(text).substr(rest), text::kLineSpace)))});
    } else {
      parsed.push_back({static_cast<char>('A' + i), lower(std::string(text::trim(text, text::kLineSpace)))});
    }
  }
  return parsed;
}

std::optional<std::string> as_option(const std::vector<Option>& options, char c) {
  const char up = upper(c);
  for (const Option& o : options) {
    if (o.letter == up) return std::string(1, up);
  }
  return std::nullopt;
}

// True when `needle` occurs in `hay` with no letter or digit on either side.
// Knuth-Morris-Pratt, so a long option against a long reply stays linear.
bool contains_word(const std::string& hay, const std::string& needle) {
  const size_t m = needle.size();
  if (m == 0 || m > hay.size()) return false;
  std::vector<size_t> border(m, 0);  // border[k]: longest proper border of needle[0..k]
  for (size_t k = 1, b = 0; k < m; ++k) {
    while (b > 0 && needle[k] != needle[b]) b = border[b - 1];
    if (needle[k] == needle[b]) ++b;
    border[k] = b;
  }
  for (size_t i = 0, matched = 0; i < hay.size(); ++i) {
    while (matched > 0 && hay[i] != needle[matched]) matched = border[matched - 1];
    if (hay[i] == needle[matched]) ++matched;
    if (matched < m) continue;
    const size_t at = i + 1 - m;
    const bool left_ok = at == 0 || !is_word_char(hay[at - 1]);
    const bool right_ok = i + 1 == hay.size() || !is_word_char(hay[i + 1]);
    if (left_ok && right_ok) return true;
    matched = border[m - 1];
  }
  return false;
}

// The letter a marker at s[at] ("answer", "option", "choice", any case)
// names, with the end of what it covers: the marker, spaces, an optional
// "is", an optional ':' or '-', spaces, then a letter, optionally in
// parentheses, that no letter or digit follows. Tried with the "is" first, so
// "answer is B" reads B, and without it, so "answer: i" still reads i.
std::optional<std::pair<char, size_t>> marker_letter(const std::string& s, size_t at) {
  const auto letter_from = [&s](size_t i) -> std::optional<std::pair<char, size_t>> {
    if (i < s.size() && (s[i] == ':' || s[i] == '-')) ++i;
    i = skip_spaces(s, i);
    if (i < s.size() && s[i] == '(') ++i;
    if (i >= s.size() || !is_letter(s[i])) return std::nullopt;
    const size_t after = i + 1;
    const auto free_after = [&s](size_t k) { return k == s.size() || !is_word_char(s[k]); };
    if (after < s.size() && s[after] == ')' && free_after(after + 1)) return std::make_pair(s[i], after + 1);
    if (free_after(after)) return std::make_pair(s[i], after);
    return std::nullopt;
  };
  const size_t spaced = skip_spaces(s, at + 6);  // all three markers have 6 letters
  if (spaced + 1 < s.size() && std::tolower(static_cast<unsigned char>(s[spaced])) == 'i' &&
      std::tolower(static_cast<unsigned char>(s[spaced + 1])) == 's') {
    if (auto found = letter_from(skip_spaces(s, spaced + 2))) return found;
  }
  return letter_from(spaced);
}

bool marker_at(const std::string& s, size_t at) {
  if (at + 6 > s.size()) return false;
  char word[6];
  for (int k = 0; k < 6; ++k) word[k] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[at + k])));
  const std::string_view seen(word, 6);
  return seen == "answer" || seen == "option" || seen == "choice";
}

// "Answer: B", "the answer is (b).", "Option C". A lower-case letter counts
// only when punctuation or the end follows, so "the answer is a chair" does
// not read as option A. The last marker that names an option wins.
std::optional<std::string> explicit_answer(const std::string& reply,
                                           const std::vector<Option>& options) {
  std::optional<std::string> found;
  for (size_t at = 0; at < reply.size();) {
    if (!marker_at(reply, at)) {
      ++at;
      continue;
    }
    const auto named = marker_letter(reply, at);
    if (!named) {
      ++at;
      continue;
    }
    const auto [c, end] = *named;
    const bool lower_ok = end == reply.size() || std::string(".),:;!").find(reply[end]) != std::string::npos;
    if (std::isupper(static_cast<unsigned char>(c)) || lower_ok) {
      if (auto letter = as_option(options, c)) found = letter;
    }
    at = end;  // markers never overlap what another one covers
  }
  return found;
}

// "B", "b.", "(B)", "B. towel", "(b) towel", "(b)towel".
std::optional<std::string> leading_letter(const std::string& reply,
                                          const std::vector<Option>& options) {
  const size_t n = reply.size();
  const bool opened = n > 0 && reply[0] == '(';
  const size_t at = opened ? 1 : 0;
  if (at >= n || !is_letter(reply[at])) return std::nullopt;
  const char c = reply[at];
  // Bare: an optional ')', then an optional '.', ':' or ')', then nothing.
  size_t end = at + 1;
  if (end < n && reply[end] == ')') ++end;
  if (end < n && std::string(".:)").find(reply[end]) != std::string::npos) ++end;
  if (end == n) return as_option(options, c);
  if (at + 1 == n) return std::nullopt;
  const char mark = reply[at + 1];
  const size_t text = skip_spaces(reply, at + 2);
  if (text == n || !single_line_from(reply, text)) return std::nullopt;
  // Labelled: a mark and at least one space before the text; "(b)" needs no space.
  const bool spaced = std::string(".):").find(mark) != std::string::npos && text > at + 2;
  const bool closed = opened && mark == ')';
  return spaced || closed ? as_option(options, c) : std::nullopt;
}

// The reply names exactly one option's text ("front-left" beats "left",
// which it contains).
std::optional<std::string> option_text(const std::string& reply,
                                       const std::vector<Option>& options) {
  const std::string low = lower(reply);
  std::vector<const Option*> hits;
  for (const Option& o : options) {
    if (contains_word(low, o.text)) hits.push_back(&o);
  }
  std::vector<const Option*> outer;
  for (const Option* a : hits) {
    const bool inside_other = std::any_of(hits.begin(), hits.end(), [&](const Option* b) {
      return b != a && b->text.size() > a->text.size() && contains_word(b->text, a->text);
    });
    if (!inside_other) outer.push_back(a);
  }
  if (outer.size() != 1) return std::nullopt;
  return std::string(1, outer.front()->letter);
}

// What reading a number found: a value, or a number too large or too small
// for a double (no answer rather than a guess).
struct NumberRead {
  bool found = false;
  std::optional<double> value;
};

// A number starting at s[i] (a digit): thousands commas folded, one decimal
// point. Moves `i` past it.
std::optional<double> read_number(const std::string& s, size_t& i) {
  std::string digits;
  for (;;) {
    while (i < s.size() && is_digit(s[i])) digits += s[i++];
    const bool thousands = i + 3 < s.size() && s[i] == ',' && is_digit(s[i + 1]) && is_digit(s[i + 2]) &&
                           is_digit(s[i + 3]) && (i + 4 == s.size() || !is_digit(s[i + 4]));
    if (!thousands) break;
    ++i;
  }
  if (i + 1 < s.size() && s[i] == '.' && is_digit(s[i + 1])) {
    digits += s[i++];
    while (i < s.size() && is_digit(s[i])) digits += s[i++];
  }
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

NumberRead first_number(const std::string& s, size_t from) {
  static const char* words[] = {"zero",    "one",     "two",       "three",    "four",
                                "five",    "six",     "seven",     "eight",    "nine",
                                "ten",     "eleven",  "twelve",    "thirteen", "fourteen",
                                "fifteen", "sixteen", "seventeen", "eighteen", "nineteen",
                                "twenty"};
  for (size_t i = from; i < s.size(); ++i) {
    // Digits or letters glued to a word ("chair#2", "b2", "someone") are not numbers.
    const bool glued = i > 0 && (is_word_char(s[i - 1]) || s[i - 1] == '#' || s[i - 1] == '_');
    if (glued || !is_word_char(s[i])) continue;
    if (is_digit(s[i])) {
      const bool negative = i > 0 && s[i - 1] == '-' && (i < 2 || !is_word_char(s[i - 2]));
      const std::optional<double> value = read_number(s, i);
      if (!value) return {true, std::nullopt};
      return {true, negative ? -*value : *value};
    }
    size_t end = i;
    while (end < s.size() && is_letter(s[end])) ++end;
    const std::string_view word(s.data() + i, end - i);
    for (int n = 0; n <= 20; ++n) {
      if (word == words[n]) return {true, static_cast<double>(n)};
    }
  }
  return {};
}

}  // namespace

std::optional<std::string> normalize_choice(const std::string& reply,
                                            const std::vector<std::string>& options) {
  const std::vector<Option> parsed = parse_options(options);
  std::string cleaned;
  for (char c : reply) {
    if (c != '*' && c != '`') cleaned += c;  // markdown emphasis and code marks
  }
  cleaned = std::string(text::trim(cleaned, text::kLineSpace));
  if (auto letter = explicit_answer(cleaned, parsed)) return letter;
  if (auto letter = leading_letter(cleaned, parsed)) return letter;
  return option_text(cleaned, parsed);
}

std::optional<double> normalize_number(const std::string& reply) {
  const std::string low = lower(reply);
  const size_t marker = low.rfind("answer");
  if (marker != std::string::npos) {
    if (const NumberRead after = first_number(low, marker + 6); after.found) return after.value;
  }
  return first_number(low, 0).value;
}

}  // namespace graft::answer
