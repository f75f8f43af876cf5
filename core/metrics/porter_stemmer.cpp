// Porter, "An algorithm for suffix stripping" (1980), steps 1a to 5b as
// published. `m` is the measure of a stem: the number of vowel-consonant
// sequences in it, written [C](VC){m}[V].
#include <string>
#include <utility>
#include <vector>

#include "metrics/caption_metrics.h"

namespace graft::metrics {
namespace {

class Stemmer {
 public:
  explicit Stemmer(std::string word) : w_(std::move(word)) {}

  std::string run() {
    step1a();
    step1b();
    step1c();
    step2();
    step3();
    step4();
    step5();
    return w_;
  }

 private:
  // A consonant is a letter other than a e i o u, and other than a y after a consonant.
  bool consonant(size_t i) const {
    switch (w_[i]) {
      case 'a': case 'e': case 'i': case 'o': case 'u': return false;
      case 'y': return i == 0 || !consonant(i - 1);
      default: return true;
    }
  }

  // The measure of w_[0, end).
  int measure(size_t end) const {
    int m = 0;
    size_t i = 0;
    while (i < end && consonant(i)) ++i;
    while (i < end) {
      while (i < end && !consonant(i)) ++i;
      if (i >= end) break;
      ++m;
      while (i < end && consonant(i)) ++i;
    }
    return m;
  }

  bool has_vowel(size_t end) const {
    for (size_t i = 0; i < end; ++i) {
      if (!consonant(i)) return true;
    }
    return false;
  }

  bool double_consonant(size_t end) const {
    return end >= 2 && w_[end - 1] == w_[end - 2] && consonant(end - 1);
  }

  // *o: the stem ends consonant-vowel-consonant, the last not w, x or y.
  bool cvc(size_t end) const {
    if (end < 3 || !consonant(end - 1) || consonant(end - 2) || !consonant(end - 3)) return false;
    const char last = w_[end - 1];
    return last != 'w' && last != 'x' && last != 'y';
  }

  bool ends(const std::string& suffix) const {
    return w_.size() >= suffix.size() && w_.compare(w_.size() - suffix.size(), suffix.size(), suffix) == 0;
  }

  size_t stem_end(const std::string& suffix) const { return w_.size() - suffix.size(); }

  void replace_suffix(const std::string& suffix, const std::string& with) {
    w_.replace(stem_end(suffix), suffix.size(), with);
  }

  // The first listed suffix the word ends with is replaced when the measure
  // of what precedes it exceeds min_measure; later suffixes are not tried.
  void rule_list(const std::vector<std::pair<std::string, std::string>>& rules, int min_measure) {
    for (const auto& [suffix, with] : rules) {
      if (!ends(suffix)) continue;
      if (measure(stem_end(suffix)) > min_measure) replace_suffix(suffix, with);
      return;
    }
  }

  void step1a() {
    if (ends("sses")) replace_suffix("sses", "ss");
    else if (ends("ies")) replace_suffix("ies", "i");
    else if (ends("ss")) return;
    else if (ends("s")) w_.pop_back();
  }

  void step1b() {
    if (ends("eed")) {
      if (measure(stem_end("eed")) > 0) w_.pop_back();
      return;
    }
    std::string removed;
    if (ends("ed") && has_vowel(stem_end("ed"))) removed = "ed";
    else if (ends("ing") && has_vowel(stem_end("ing"))) removed = "ing";
    if (removed.empty()) return;
    w_.erase(stem_end(removed));
    if (ends("at") || ends("bl") || ends("iz")) {
      w_ += 'e';
    } else if (double_consonant(w_.size())) {
      const char last = w_.back();
      if (last != 'l' && last != 's' && last != 'z') w_.pop_back();
    } else if (measure(w_.size()) == 1 && cvc(w_.size())) {
      w_ += 'e';
    }
  }

  void step1c() {
    if (ends("y") && has_vowel(w_.size() - 1)) w_.back() = 'i';
  }

  void step2() {
    rule_list({{"ational", "ate"}, {"tional", "tion"}, {"enci", "ence"}, {"anci", "ance"},
               {"izer", "ize"}, {"abli", "able"}, {"alli", "al"}, {"entli", "ent"},
               {"eli", "e"}, {"ousli", "ous"}, {"ization", "ize"}, {"ation", "ate"},
               {"ator", "ate"}, {"alism", "al"}, {"iveness", "ive"}, {"fulness", "ful"},
               {"ousness", "ous"}, {"aliti", "al"}, {"iviti", "ive"}, {"biliti", "ble"}},
              0);
  }

  void step3() {
    rule_list({{"icate", "ic"}, {"ative", ""}, {"alize", "al"}, {"iciti", "ic"},
               {"ical", "ic"}, {"ful", ""}, {"ness", ""}},
              0);
  }

  void step4() {
    static const std::vector<std::string> suffixes = {
        "al", "ance", "ence", "er", "ic", "able", "ible", "ant", "ement", "ment", "ent",
        "ion", "ou", "ism", "ate", "iti", "ous", "ive", "ize"};
    // The longest matching suffix decides (ement before ment before ent).
    std::string found;
    for (const std::string& s : suffixes) {
      if (ends(s) && s.size() > found.size()) found = s;
    }
    if (found.empty()) return;
    const size_t end = stem_end(found);
    if (measure(end) <= 1) return;
    if (found == "ion" && !(end > 0 && (w_[end - 1] == 's' || w_[end - 1] == 't'))) return;
    w_.erase(end);
  }

  void step5() {
    if (ends("e")) {
      const size_t end = w_.size() - 1;
      const int m = measure(end);
      if (m > 1 || (m == 1 && !cvc(end))) w_.pop_back();
    }
    if (measure(w_.size()) > 1 && double_consonant(w_.size()) && w_.back() == 'l') w_.pop_back();
  }

  std::string w_;
};

}  // namespace

std::string porter_stem(const std::string& word) {
  if (word.size() <= 2) return word;
  for (char c : word) {
    if (c < 'a' || c > 'z') return word;
  }
  return Stemmer(word).run();
}

}  // namespace graft::metrics
