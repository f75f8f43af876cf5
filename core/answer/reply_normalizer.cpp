// Turning a model's free-text reply into the benchmark's answer format. The
// rules prefer an explicit answer over incidental mentions and give up
// (nullopt) rather than guess when the reply names no single option.
#include <algorithm>
#include <cctype>
#include <regex>

#include "answer/answer.h"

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

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

std::vector<Option> parse_options(const std::vector<std::string>& options) {
  static const std::regex lettered(R"(^\s*\(?([A-Za-z])[.):]\s*(.*)$)");
  std::vector<Option> parsed;
  for (size_t i = 0; i < options.size(); ++i) {
    std::smatch m;
    if (std::regex_match(options[i], m, lettered)) {
      parsed.push_back({static_cast<char>(std::toupper(m[1].str()[0])), lower(trim(m[2].str()))});
    } else {
      parsed.push_back({static_cast<char>('A' + i), lower(trim(options[i]))});
    }
  }
  return parsed;
}

std::optional<std::string> as_option(const std::vector<Option>& options, char c) {
  const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const Option& o : options) {
    if (o.letter == up) return std::string(1, up);
  }
  return std::nullopt;
}

// True when `needle` occurs in `hay` with no letter or digit on either side.
bool contains_word(const std::string& hay, const std::string& needle) {
  if (needle.empty()) return false;
  for (size_t at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) {
    const bool left_ok = at == 0 || !is_word_char(hay[at - 1]);
    const size_t end = at + needle.size();
    const bool right_ok = end == hay.size() || !is_word_char(hay[end]);
    if (left_ok && right_ok) return true;
  }
  return false;
}

// "Answer: B", "the answer is (b).", "Option C". A lower-case letter counts
// only when punctuation or the end follows, so "the answer is a chair" does
// not read as option A.
std::optional<std::string> explicit_answer(const std::string& reply,
                                           const std::vector<Option>& options) {
  static const std::regex marker(
      R"((?:answer|option|choice)\s*(?:is\s*)?[:\-]?\s*\(?([A-Za-z])\)?(?=$|[^A-Za-z0-9]))",
      std::regex::icase);
  std::optional<std::string> found;
  for (auto it = std::sregex_iterator(reply.begin(), reply.end(), marker);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const char c = m[1].str()[0];
    const size_t end = static_cast<size_t>(m.position(0) + m.length(0));
    const bool lower_ok = end == reply.size() || std::string(".),:;!").find(reply[end]) !=
                                                     std::string::npos;
    if (std::isupper(static_cast<unsigned char>(c)) || lower_ok) {
      if (auto letter = as_option(options, c)) found = letter;  // the last marker wins
    }
  }
  return found;
}

// "B", "b.", "(B)", "B. towel", "(b) towel".
std::optional<std::string> leading_letter(const std::string& reply,
                                          const std::vector<Option>& options) {
  static const std::regex bare(R"(^\(?([A-Za-z])\)?[.:)]?$)");
  static const std::regex labelled(R"(^\(?([A-Za-z])[.):]\s+\S.*$|^\(([A-Za-z])\)\s*\S.*$)");
  std::smatch m;
  if (std::regex_match(reply, m, bare)) return as_option(options, m[1].str()[0]);
  if (std::regex_match(reply, m, labelled)) {
    return as_option(options, (m[1].matched ? m[1] : m[2]).str()[0]);
  }
  return std::nullopt;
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

// A number starting at s[i] (a digit): thousands commas folded, one decimal
// point. Moves `i` past it.
double read_number(const std::string& s, size_t& i) {
  std::string digits;
  for (;;) {
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) digits += s[i++];
    const bool thousands = i + 3 < s.size() && s[i] == ',' &&
                           std::isdigit(static_cast<unsigned char>(s[i + 1])) &&
                           std::isdigit(static_cast<unsigned char>(s[i + 2])) &&
                           std::isdigit(static_cast<unsigned char>(s[i + 3])) &&
                           (i + 4 == s.size() || !std::isdigit(static_cast<unsigned char>(s[i + 4])));
    if (!thousands) break;
    ++i;
  }
  if (i + 1 < s.size() && s[i] == '.' && std::isdigit(static_cast<unsigned char>(s[i + 1]))) {
    digits += s[i++];
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) digits += s[i++];
  }
  return std::stod(digits);
}

std::optional<double> first_number(const std::string& s, size_t from) {
  static const char* words[] = {"zero",    "one",     "two",       "three",    "four",
                                "five",    "six",     "seven",     "eight",    "nine",
                                "ten",     "eleven",  "twelve",    "thirteen", "fourteen",
                                "fifteen", "sixteen", "seventeen", "eighteen", "nineteen",
                                "twenty"};
  for (size_t i = from; i < s.size(); ++i) {
    // Digits or letters glued to a word ("chair#2", "b2", "someone") are not numbers.
    const bool glued = i > 0 && (is_word_char(s[i - 1]) || s[i - 1] == '#' || s[i - 1] == '_');
    if (glued || !is_word_char(s[i])) continue;
    if (std::isdigit(static_cast<unsigned char>(s[i]))) {
      const bool negative = i > 0 && s[i - 1] == '-' && (i < 2 || !is_word_char(s[i - 2]));
      const double value = read_number(s, i);
      return negative ? -value : value;
    }
    size_t end = i;
    while (end < s.size() && std::isalpha(static_cast<unsigned char>(s[end]))) ++end;
    const std::string word = s.substr(i, end - i);
    for (int n = 0; n <= 20; ++n) {
      if (word == words[n]) return n;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> normalize_choice(const std::string& reply,
                                            const std::vector<std::string>& options) {
  const std::vector<Option> parsed = parse_options(options);
  std::string cleaned;
  for (char c : reply) {
    if (c != '*' && c != '`') cleaned += c;  // markdown emphasis and code marks
  }
  cleaned = trim(cleaned);
  if (auto letter = explicit_answer(cleaned, parsed)) return letter;
  if (auto letter = leading_letter(cleaned, parsed)) return letter;
  return option_text(cleaned, parsed);
}

std::optional<double> normalize_number(const std::string& reply) {
  const std::string low = lower(reply);
  const size_t marker = low.rfind("answer");
  if (marker != std::string::npos) {
    if (auto value = first_number(low, marker + 6)) return value;
  }
  return first_number(low, 0);
}

}  // namespace graft::answer
