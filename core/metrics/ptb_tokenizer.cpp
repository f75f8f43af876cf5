#include "metrics/ptb_tokenizer.h"

#include <array>

namespace graft::metrics {
namespace {

bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }
bool is_letter(unsigned char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c >= 0x80; }
bool is_word_byte(unsigned char c) { return is_letter(c) || is_digit(c); }
bool is_space(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

// Lower-cases ASCII and maps the curly quotes (U+2018/2019, U+201C/201D) to
// their ASCII forms, so "it’s" splits like "it's".
std::string normalized(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = text[i];
    if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80) {
      const unsigned char last = text[i + 2];
      if (last == 0x98 || last == 0x99) {
        out += '\'';
        i += 2;
        continue;
      }
      if (last == 0x9C || last == 0x9D) {
        out += '"';
        i += 2;
        continue;
      }
    }
    out += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : static_cast<char>(c);
  }
  return out;
}

// The tokens the toolkit removes after tokenising (rule 6).
bool is_dropped_punctuation(const std::string& token) {
  static const std::array<const char*, 14> dropped = {"'", "\"", "`", "(", ")", "[", "]",
                                                      "{", "}", "?", "!", ",", ":", ";"};
  if (token.find_first_not_of('.') == std::string::npos) return true;  // . and ...
  if (token.find_first_not_of('-') == std::string::npos) return true;  // - and --
  for (const char* d : dropped) {
    if (token == d) return true;
  }
  return false;
}

class Scanner {
 public:
  explicit Scanner(std::string text) : s_(std::move(text)) {}

  std::vector<std::string> run() {
    while (i_ < s_.size()) {
      const unsigned char c = s_[i_];
      if (is_space(c)) {
        ++i_;
      } else if (is_word_byte(c)) {
        word();
      } else {
        punctuation();
      }
    }
    return std::move(tokens_);
  }

 private:
  unsigned char at(size_t i) const { return i < s_.size() ? static_cast<unsigned char>(s_[i]) : 0; }

  // True when the byte at i may join the word that ends just before it (rule 3).
  bool continues_word(size_t i) const {
    const unsigned char p = at(i), before = at(i - 1), after = at(i + 1);
    if (!is_word_byte(after)) return false;
    if (p == '-' || p == '/') return true;
    if ((p == '.' || p == ',') && is_digit(before) && is_digit(after)) return true;
    return p == '.' && is_letter(before) && is_letter(after);
  }

  void word() {
    const size_t start = i_;
    while (i_ < s_.size() && (is_word_byte(at(i_)) || continues_word(i_))) ++i_;
    std::string text = s_.substr(start, i_ - start);
    if (at(i_) == '\'' && split_clitic(text)) return;
    if (text == "cannot") {
      tokens_.push_back("can");
      tokens_.push_back("not");
      return;
    }
    tokens_.push_back(std::move(text));
  }

  // Rule 4; i_ is at the apostrophe after `text`.
  bool split_clitic(std::string& text) {
    if (text.size() >= 2 && text.back() == 'n' && at(i_ + 1) == 't' && !is_word_byte(at(i_ + 2))) {
      text.pop_back();
      tokens_.push_back(std::move(text));
      tokens_.push_back("n't");
      i_ += 2;
      return true;
    }
    static const std::array<std::string_view, 6> clitics = {"s", "m", "d", "re", "ve", "ll"};
    for (std::string_view clitic : clitics) {
      if (std::string_view(s_).substr(i_ + 1, clitic.size()) == clitic &&
          !is_word_byte(at(i_ + 1 + clitic.size()))) {
        tokens_.push_back(std::move(text));
        tokens_.push_back("'" + std::string(clitic));
        i_ += 1 + clitic.size();
        return true;
      }
    }
    return false;
  }

  void punctuation() {
    const char c = s_[i_];
    size_t end = i_ + 1;
    if (c == '.' || c == '-') {
      while (end < s_.size() && s_[end] == c) ++end;
    }
    std::string token = s_.substr(i_, end - i_);
    i_ = end;
    if (!is_dropped_punctuation(token)) tokens_.push_back(std::move(token));
  }

  std::string s_;
  size_t i_ = 0;
  std::vector<std::string> tokens_;
};

}  // namespace

std::vector<std::string> ptb_tokenize(std::string_view text) { return Scanner(normalized(text)).run(); }

std::string ptb_tokenized(std::string_view text) {
  std::string out;
  for (const std::string& token : ptb_tokenize(text)) {
    if (!out.empty()) out += ' ';
    out += token;
  }
  return out;
}

}  // namespace graft::metrics
