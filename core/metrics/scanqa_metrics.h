// ScanQA scoring as its scorer defines it: EM@1 (the top answer is exactly one
// of the reference answers), the unigram F-value (1 on an exact match, else the
// best over the references of the harmonic mean of unigram precision and
// recall), and the caption metrics of caption_metrics.h over the top answers
// against all references. All in percent. The scorer lemmatises with WordNet
// before the F-value; this one compares the words as they are (lemma-free).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "metrics/caption_metrics.h"

namespace graft::metrics {

// A model's reply as ScanQA's answers are written: the first line, lower case,
// ASCII punctuation removed except apostrophes and hyphens inside a word,
// spaces collapsed ("The Brown chair." -> "the brown chair"; articles stay, as
// ScanQA's answers have them too).
std::string normalize_scanqa_answer(std::string_view reply);

bool scanqa_exact_match(const std::string& prediction, const std::vector<std::string>& answers);

// The F-value of one prediction: words are split on whitespace; precision is
// the share of the prediction's words found among the answer's words (with
// repeats, as the scorer counts them), recall the reverse. An empty
// prediction or answer scores 0 (the scorer would divide by zero).
double scanqa_f_value(const std::string& prediction, const std::vector<std::string>& answers);

// ScanQA's question classes, by the scorer's first-match rules on the raw
// question: "Where" -> Place, "How many" -> Number, "What color" / "What is
// the color" -> Color, "What shape" / "What type" / "What kind" -> Object
// nature, "What is" -> Object, else Other.
std::string scanqa_question_class(std::string_view question);

struct ScanqaItem {
  std::string question_id;
  std::string question;
  std::vector<std::string> answers;  // references, at least one
  std::string prediction;            // already normalised
};

struct ScanqaClassScore {
  int questions = 0;
  double em1 = 0, f_value = 0;  // percent
};

struct ScanqaReport {
  int questions = 0;
  double em1 = 0, f_value = 0;  // percent
  CaptionScores captions;
  std::map<std::string, ScanqaClassScore> by_class;

  // {"questions", "EM@1", "F-value", "BLEU-1".."CIDEr", "METEOR_stages", "classes": {...}}
  nlohmann::json to_json() const;
  std::string table() const;
};

// InvalidRequest for an empty list or an item without answers.
ScanqaReport score_scanqa(const std::vector<ScanqaItem>& items);

}  // namespace graft::metrics
