// BLEU, ROUGE-L, CIDEr-D and METEOR (exact + stem) against examples worked by
// hand from the metric definitions; the arithmetic is in each comment.
#include "metrics/caption_metrics.h"
#include "wire/wire.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace graft::metrics {
namespace {

Tokens words(const std::string& text) {
  Tokens out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

CaptionExample example(const std::string& candidate, std::initializer_list<const char*> references) {
  CaptionExample e{words(candidate), {}};
  for (const char* r : references) e.references.push_back(words(r));
  return e;
}

TEST(Bleu, WorkedExampleWithBrevityPenalty) {
  // c = 5; reference lengths 6 and 3: |6-5| = 1 < |3-5| = 2, so r = 6.
  // 1-grams: a cat on the mat all in a reference           5/5
  // 2-grams: a cat (ref 2), on the, the mat (ref 1); not cat on   3/4
  // 3-grams: on the mat only                               1/3
  // 4-grams: a cat on the, cat on the mat: none            0/2
  // BP = exp(1 - 6/5) = exp(-0.2) = 0.818731
  // BLEU-1 = 1 * BP = 0.818731;  BLEU-2 = (1 * 3/4)^(1/2) BP = 0.709042
  // BLEU-3 = (1 * 3/4 * 1/3)^(1/3) BP = 0.25^(1/3) BP = 0.515768
  // BLEU-4 = (1 * 3/4 * 1/3 * (0 + 1e-15) / (2 + 1e-9))^(1/4) BP = 8.657e-5:
  //          the toolkit's smoothing keeps it off zero.
  const auto s = corpus_bleu({example("a cat on the mat", {"the cat is on the mat", "a cat sat"})});
  const double bp = std::exp(-0.2);
  EXPECT_EQ(s.candidate_length, 5);
  EXPECT_EQ(s.reference_length, 6);
  EXPECT_NEAR(s.bleu[0], bp, 1e-9);
  EXPECT_NEAR(s.bleu[1], std::sqrt(0.75) * bp, 1e-9);
  EXPECT_NEAR(s.bleu[2], std::cbrt(0.25) * bp, 1e-9);
  EXPECT_NEAR(s.bleu[3], std::pow(0.25 * 1e-15 / 2, 0.25) * bp, 1e-12);
  EXPECT_NEAR(s.bleu[3], 8.657e-5, 1e-8);
}

TEST(Bleu, CandidateLongerThanEveryReferenceHasNoPenalty) {
  // c = 7, references 3 and 2: closest r = 3, c > r so BP = 1.
  // 1-grams: a cat sat the match (on mat today do not)     4/7
  // 2-grams: a cat, cat sat                                2/6
  // 3-grams: a cat sat                                     1/5
  // BLEU-1 = 4/7 = 0.571429; BLEU-2 = (4/7 * 1/3)^(1/2) = 0.436436;
  // BLEU-3 = (4/7 * 1/3 * 1/5)^(1/3) = 0.336478
  const auto s = corpus_bleu({example("a cat sat on the mat today", {"a cat sat", "the cat"})});
  EXPECT_EQ(s.reference_length, 3);
  EXPECT_NEAR(s.bleu[0], 4.0 / 7, 1e-9);
  EXPECT_NEAR(s.bleu[1], std::sqrt(4.0 / 7 / 3), 1e-9);
  EXPECT_NEAR(s.bleu[2], std::cbrt(4.0 / 7 / 3 / 5), 1e-9);
}

TEST(Bleu, ClosestLengthTieTakesTheShorterReference) {
  // c = 4, references 3 and 5 are both 1 away: r = 3, so BP = 1 and BLEU-1 = 4/4.
  // Taking 5 would give BP = exp(1 - 5/4) = 0.7788.
  const auto s = corpus_bleu({example("a b c d", {"a b c d e", "a b c"})});
  EXPECT_EQ(s.reference_length, 3);
  EXPECT_NEAR(s.bleu[0], 1.0, 1e-9);
}

TEST(Bleu, CountsArePooledOverTheCorpus) {
  // "a b c" | "a b c" and "d" | "e": 1-grams (3 + 0) / (3 + 1) = 3/4,
  // 2-grams (2 + 0) / (2 + 0) = 1: BLEU-2 = (3/4 * 1)^(1/2) = 0.866025, where a
  // mean of sentence scores would give (1 + 0) / 2.
  const auto s = corpus_bleu({example("a b c", {"a b c"}), example("d", {"e"})});
  EXPECT_NEAR(s.bleu[0], 0.75, 1e-9);
  EXPECT_NEAR(s.bleu[1], std::sqrt(0.75), 1e-9);
}

TEST(Bleu, EmptyCandidateScoresZero) {
  // c = 0: precisions are 1e-15 / 1e-9, but BP = exp(1 - r / 1e-15) = 0.
  const auto s = corpus_bleu({example("", {"a b"})});
  for (double b : s.bleu) EXPECT_EQ(b, 0.0);
}

TEST(RougeL, PrecisionAndRecallAreEachTheBestOverReferences) {
  // ref 1 "the cat is on the mat": LCS "cat on the mat" = 4, P = 4/5, R = 4/6
  // ref 2 "a cat sat": LCS "a cat" = 2, P = 2/5, R = 2/3
  // P = 0.8, R = 2/3: F = (1 + 1.44) P R / (R + 1.44 P) = 1.301333 / 1.818667 = 0.715543
  EXPECT_NEAR(rouge_l(example("a cat on the mat", {"the cat is on the mat", "a cat sat"})), 0.7155425219941348,
              1e-12);
  // Identical: P = R = 1, F = 2.44 / 2.44 = 1.
  EXPECT_DOUBLE_EQ(rouge_l(example("brown chair", {"brown chair"})), 1.0);
}

TEST(RougeL, EmptyCandidateAndCorpusMean) {
  EXPECT_EQ(rouge_l(example("", {"a b"})), 0.0);
  // (1 + 0) / 2
  EXPECT_DOUBLE_EQ(corpus_rouge_l({example("a", {"a"}), example("b", {"c"})}), 0.5);
}

TEST(CiderD, TwoExampleCorpus) {
  // N = 2, so idf = log 2 - log max(1, df) with every df here 0 or 1: each
  // weight is L = log 2. Example 1, "a b" | "a b": the 1-gram vectors are
  // (L, L) on both sides, cosine 2L^2 / (sqrt2 L sqrt2 L) = 1; 2-grams: 1;
  // 3- and 4-grams are empty (0). Bigram lengths 1 and 1: penalty 1.
  // Score = mean(1, 1, 0, 0) * 10 = 5. Example 2, "c" | "d": no overlap, 0.
  const auto scores = cider_d_scores({example("a b", {"a b"}), example("c", {"d"})});
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_NEAR(scores[0], 5.0, 1e-12);
  EXPECT_EQ(scores[1], 0.0);
  EXPECT_NEAR(corpus_cider_d({example("a b", {"a b"}), example("c", {"d"})}), 2.5, 1e-12);
}

TEST(CiderD, LengthPenaltyForALongerCandidate) {
  // "a b c" | "a b" (and "x" | "y" so N = 2; every weight L = log 2):
  // 1-grams: candidate (a, b, c), reference (a, b): 2L^2 / (sqrt3 L sqrt2 L) = 2/sqrt6
  // 2-grams: (ab, bc) vs (ab): L^2 / (sqrt2 L L) = 1/sqrt2
  // 3-grams: the reference has none: 0
  // bigram lengths 2 and 1: delta = 1, penalty exp(-1 / (2 * 36)) = exp(-1/72)
  // Score = 10 (2/sqrt6 + 1/sqrt2) exp(-1/72) / 4 = 3.756471; corpus /2 = 1.878236
  const double expected = 10 * (2 / std::sqrt(6.0) + 1 / std::sqrt(2.0)) * std::exp(-1.0 / 72) / 4;
  const auto scores = cider_d_scores({example("a b c", {"a b"}), example("x", {"y"})});
  EXPECT_NEAR(scores[0], expected, 1e-12);
  EXPECT_NEAR(expected / 2, 1.8782355985150687, 1e-12);
}

TEST(CiderD, RepeatedWordsAreClippedAtTheReferenceWeight) {
  // "a a" | "a b" (and "x" | "y"): candidate 1-gram a has tf 2, weight 2L, norm 2L;
  // reference (a: L, b: L), norm sqrt2 L. Clipped: min(2L, L) L / (2L sqrt2 L) =
  // 1 / (2 sqrt2) = 0.353553 (unclipped would be 0.707107). 2-grams "a a" vs
  // "a b": 0. Lengths 1 and 1: no penalty. Score = 10 * 0.353553 / 4 = 0.883883.
  const auto scores = cider_d_scores({example("a a", {"a b"}), example("x", {"y"})});
  EXPECT_NEAR(scores[0], 10 / (2 * std::sqrt(2.0)) / 4, 1e-12);
}

TEST(CiderD, SingleExampleCorpusScoresZero) {
  // N = 1: idf = log 1 - log max(1, df) = 0 for every n-gram, all vectors are 0.
  EXPECT_EQ(corpus_cider_d({example("a brown chair", {"a brown chair"})}), 0.0);
}

TEST(CiderD, EmptyCandidateScoresZero) {
  EXPECT_EQ(cider_d_scores({example("", {"a b"}), example("c", {"c"})})[0], 0.0);
}

TEST(CaptionMetrics, RefuseACorpusTheToolkitWouldAssertOn) {
  EXPECT_THROW(corpus_bleu({}), Error);
  EXPECT_THROW(corpus_cider_d({CaptionExample{words("a"), {}}}), Error);
  EXPECT_THROW(meteor_exact_stem({CaptionExample{words("a"), {}}}), Error);
}

TEST(Meteor, ExactAndStemStagesWithFragmentation) {
  // "the cats sat" | "the cat sat on the mat":
  // exact: the -> 0, sat -> 2; stem: cats -> cat at 1 (weight 0.6). m = 3,
  // weighted matches 2.6: P = 2.6/3, R = 2.6/6,
  // Fmean = P R / (0.85 P + 0.15 R) = 0.375556 / 0.801667 = 0.468469.
  // One chunk (0-1-2 -> 0-1-2), not the whole reference: frag = 1/3,
  // penalty = 0.6 (1/3)^0.2 = 0.481645. Score = (1 - 0.481645) 0.468469 = 0.242833.
  const double p = 2.6 / 3, r = 2.6 / 6;
  const double fmean = p * r / (0.85 * p + 0.15 * r);
  const double expected = (1 - 0.6 * std::pow(1.0 / 3, 0.2)) * fmean;
  const auto s = meteor_exact_stem({example("the cats sat", {"a dog", "the cat sat on the mat"})});
  EXPECT_NEAR(s.per_example[0], expected, 1e-12);
  EXPECT_NEAR(expected, 0.2428, 1e-4);
}

TEST(Meteor, CorpusScoreComesFromSummedStatistics) {
  // "a cat" | "a cat": whole match in one chunk, no penalty: 1.
  // "mat the" | "the mat": P = R = 1, 2 chunks of 2 matches: 1 - 0.6 (2/2)^0.2 = 0.4.
  // Corpus: lengths 4 and 4, 4 matches, 3 chunks: 1 - 0.6 (3/4)^0.2 = 0.433547
  // (the mean of the two would be 0.7).
  const auto s = meteor_exact_stem({example("a cat", {"a cat"}), example("mat the", {"the mat"})});
  EXPECT_DOUBLE_EQ(s.per_example[0], 1.0);
  EXPECT_NEAR(s.per_example[1], 0.4, 1e-12);
  EXPECT_NEAR(s.score, 1 - 0.6 * std::pow(0.75, 0.2), 1e-12);
}

TEST(Meteor, EmptyCandidateScoresZero) {
  EXPECT_EQ(meteor_exact_stem({example("", {"a"})}).score, 0.0);
}

TEST(PorterStem, PublishedExamples) {
  const std::pair<const char*, const char*> cases[] = {
      {"caresses", "caress"}, {"ponies", "poni"},   {"cats", "cat"},         {"agreed", "agre"},
      {"hopping", "hop"},     {"filing", "file"},   {"happy", "happi"},      {"relational", "relat"},
      {"electrical", "electr"}, {"running", "run"}, {"tables", "tabl"},      {"controll", "control"},
      {"rate", "rate"},       {"cease", "ceas"},    {"generalizations", "gener"}, {"on", "on"},
      {"tv's", "tv's"}};
  for (const auto& [word, stem] : cases) EXPECT_EQ(porter_stem(word), stem) << word;
}

TEST(CaptionScores, TokenisesRawTextAndReportsPercent) {
  // "The chair." and "the chair" tokenise alike: every metric is at its maximum
  // except CIDEr (one example, so 0): BLEU-1 = 100, ROUGE-L = 100, METEOR = 100.
  const CaptionScores s = caption_scores({{"The chair.", {"the chair"}}});
  EXPECT_NEAR(s.bleu[0], 100.0, 1e-6);
  EXPECT_NEAR(s.bleu[1], 100.0, 1e-6);
  EXPECT_NEAR(s.rouge_l, 100.0, 1e-9);
  EXPECT_NEAR(s.meteor, 100.0, 1e-9);
  EXPECT_EQ(s.cider, 0.0);
  EXPECT_EQ(wire::to_json(s)["METEOR_stages"], "exact+stem");
}

}  // namespace
}  // namespace graft::metrics
