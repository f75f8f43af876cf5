// ScanQA's Top1/Top10 EM, EM-R, its lemma-free F-value, question classes and answer normalisation.
#include "metrics/scanqa_metrics.h"
#include "wire/wire.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace graft::metrics {
namespace {

TEST(ScanqaAnswer, NormalisesAReplyToAnAnswerPhrase) {
  EXPECT_EQ(normalize_scanqa_answer("The Brown chair."), "the brown chair");
  EXPECT_EQ(normalize_scanqa_answer("  On the TABLE!\nBecause it is there."), "on the table");
  EXPECT_EQ(normalize_scanqa_answer("it's a t-shirt"), "it's a t-shirt");
  EXPECT_EQ(normalize_scanqa_answer("'quoted', two (2)"), "quoted two 2");
  EXPECT_EQ(normalize_scanqa_answer(""), "");
}

TEST(ScanqaFValue, BestUnigramHarmonicMeanOverAnswers) {
  // vs "black chair": P = 1/2 (chair), R = 1/2: F = 0.5
  // vs "brown":       P = 1/2, R = 1/1: F = 2 (1/2)(1) / (3/2) = 2/3
  EXPECT_NEAR(scanqa_f_value("brown chair", {"black chair", "brown"}), 2.0 / 3, 1e-12);
  // An exact match is 1 however the words compare.
  EXPECT_EQ(scanqa_f_value("brown", {"brown"}), 1.0);
  // Repeats count, as the scorer's ratio does: "chair chair" vs "chair" has
  // P = 2/2, R = 1/1: F = 1 without being an exact match.
  EXPECT_EQ(scanqa_f_value("chair chair", {"chair"}), 1.0);
  EXPECT_FALSE(scanqa_exact_match("chair chair", {"chair"}));
  // Empty prediction: the scorer divides by zero; here 0.
  EXPECT_EQ(scanqa_f_value("", {"chair"}), 0.0);
}

TEST(ScanqaScore, RawExactMatchBesideTheRefinedOne) {
  // score.py compares the answers as given: "Brown." is no "brown"; EM-R
  // normalises both sides; Top10 finds the right answer third.
  const ScanqaReport r = score_scanqa({{"q1", "What color is the chair?", {"brown"}, {"Brown."}},
                                       {"q2", "What is it?", {"chair"}, {"table", "desk", "chair"}}});
  EXPECT_DOUBLE_EQ(r.all.top1_em, 0.0);
  EXPECT_DOUBLE_EQ(r.all.top10_em, 50.0);
  EXPECT_DOUBLE_EQ(r.all.em_r, 50.0);
  EXPECT_TRUE(scanqa_refined_match("The Brown chair!", {"the brown chair"}));
  EXPECT_FALSE(scanqa_exact_match("The Brown chair!", {"the brown chair"}));
}

TEST(ScanqaQuestionClass, TheScorersFirstMatchRules) {
  EXPECT_EQ(scanqa_question_class("Where is the brown chair placed?"), "Place");
  EXPECT_EQ(scanqa_question_class("How many chairs are there?"), "Number");
  EXPECT_EQ(scanqa_question_class("What is the color of the chair?"), "Color");
  EXPECT_EQ(scanqa_question_class("What color is the sofa?"), "Color");
  EXPECT_EQ(scanqa_question_class("What kind of table is it?"), "Object nature");
  EXPECT_EQ(scanqa_question_class("What shape is the rug?"), "Object nature");
  EXPECT_EQ(scanqa_question_class("What is on the table?"), "Object");
  EXPECT_EQ(scanqa_question_class("Which chair is closest?"), "Other");
}

TEST(ScanqaScore, WorkedTwoQuestionRun) {
  // q1: "brown" in ["brown"]: EM 1, F 1.
  // q2: "on the table" vs ["on table", "on desk"]: EM 0;
  //     F vs "on table" = 2 (2/3)(1) / (5/3) = 0.8, vs "on desk" 0.4: F = 0.8.
  // Top1 EM = 50, F = (1 + 0.8) / 2 = 90.
  // BLEU-1: c = 1 + 3, r = 1 + 2 (closest), c > r; clipped 1-grams 1 + 2 = 3: 3/4 = 75.
  // ROUGE-L: q1 1; q2 P = max(2/3, 1/3), R = max(1, 1/2):
  //   2.44 (2/3) / (1 + 1.44 (2/3)) = 0.829932; mean 0.914966 -> 91.4966.
  const ScanqaReport r = score_scanqa({{"q1", "What color is the chair?", {"brown"}, {"brown"}},
                                       {"q2", "Where is the lamp?", {"on table", "on desk"}, {"on the table"}}});
  EXPECT_EQ(r.all.questions, 2);
  EXPECT_DOUBLE_EQ(r.all.top1_em, 50.0);
  EXPECT_DOUBLE_EQ(r.all.top10_em, 50.0);
  EXPECT_DOUBLE_EQ(r.all.em_r, 50.0);
  EXPECT_NEAR(r.all.f_value, 90.0, 1e-9);
  EXPECT_NEAR(r.captions.bleu[0], 75.0, 1e-6);
  EXPECT_NEAR(r.captions.rouge_l, 100 * (1 + 2.44 * (2.0 / 3) / (1 + 1.44 * 2.0 / 3)) / 2, 1e-9);
  EXPECT_DOUBLE_EQ(r.by_class.at("Color").top1_em, 100.0);
  EXPECT_DOUBLE_EQ(r.by_class.at("Place").top1_em, 0.0);
  EXPECT_NEAR(r.by_class.at("Place").f_value, 80.0, 1e-9);
  const auto json = wire::to_json(r);
  EXPECT_EQ(json["Top1 (EM)"], 50.0);
  EXPECT_EQ(json["classes"]["Place"]["questions"], 1);
  EXPECT_NE(r.table().find("METEOR (exact+stem)"), std::string::npos);
}

TEST(ScanqaScore, RefusesQuestionsWithoutAnswers) {
  EXPECT_THROW(score_scanqa({}), Error);
  EXPECT_THROW(score_scanqa({{"q1", "What is it?", {}, {"chair"}}}), Error);
}

}  // namespace
}  // namespace graft::metrics
