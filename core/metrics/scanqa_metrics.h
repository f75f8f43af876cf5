// ScanQA scoring under the `scanqa` rule, as ScanQA's scripts/score.py
// defines it on the answers as given: Top1 (EM) (the top answer is exactly one
// of the reference answers), Top10 (EM) (one of the ranked answers is), Top1
// (F-value) (1 on an exact match, else the best over the references of the
// harmonic mean of unigram precision and recall); beside them EM-R, the
// refined exact match later generative-model papers report, here on both
// sides normalised by normalize_scanqa_answer; and the caption metrics of
// caption_metrics.h over the normalised top answers against all references.
// All in percent. The scorer lemmatises with WordNet before the F-value; this
// one compares the words as they are (lemma-free).
#pragma once

#include <map>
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

// The answer is one of the references, byte for byte.
bool scanqa_exact_match(const std::string& prediction, const std::vector<std::string>& answers);
// EM-R: the same after normalising both sides.
bool scanqa_refined_match(const std::string& prediction, const std::vector<std::string>& answers);

// The F-value of one prediction: words are split on whitespace; precision is
// the share of the prediction's words found among the answer's words (with
// repeats, as the scorer counts them), recall the reverse. An empty
// prediction or answer scores 0 (the scorer divides by zero there).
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
  // The model's answers as it gave them, best first (ScanQA's answer_top10);
  // none is an empty answer.
  std::vector<std::string> predictions;
};

struct ScanqaScores {
  int questions = 0;
  double top1_em = 0, top10_em = 0, f_value = 0, em_r = 0;  // percent, after finish()
  void add(const ScanqaItem& item);
  // numpy's mean of each per-question list, times 100, as score.py reports.
  void finish();

 private:
  std::vector<double> top1_, top10_, f_, em_r_;
};

struct ScanqaReport {
  ScanqaScores all;
  CaptionScores captions;
  std::map<std::string, ScanqaScores> by_class;  // score.py's question classes

  std::string table() const;
};

// BadArgument for an empty list or an item without answers.
ScanqaReport score_scanqa(const std::vector<ScanqaItem>& items);

}  // namespace graft::metrics
