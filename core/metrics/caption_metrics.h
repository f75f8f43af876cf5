// The COCO caption metrics as the pycocoevalcap toolkit computes them, over
// already tokenised sentences (ptb_tokenizer.h makes them from raw text):
//  - BLEU-1..4 at corpus level: clipped n-gram counts and lengths summed over
//    the corpus, the reference length per sentence being the reference closest
//    in length to the candidate (the shorter one on a tie), one brevity penalty
//    exp(1 - r/c) for the corpus when c < r, and the toolkit's smoothing of every
//    precision as (matches + 1e-15) / (guesses + 1e-9).
//  - ROUGE-L: the longest common subsequence F-measure with beta = 1.2, the
//    precision and the recall each the best over the references, averaged
//    over the corpus.
//  - CIDEr-D: tf-idf n-gram vectors (n = 1..4) with the document frequency
//    counted over the reference sets of the corpus, cosine similarity with the
//    candidate's weights clipped at the reference's, a Gaussian length penalty
//    (sigma = 6), averaged over n and the references, times 10, averaged over
//    the corpus.
//  - METEOR, the exact and stem stages only (meteor_exact_stem): see there.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace graft::metrics {

using Tokens = std::vector<std::string>;

// One candidate and its references (at least one), tokenised.
struct CaptionExample {
  Tokens candidate;
  std::vector<Tokens> references;
};

struct BleuScores {
  std::array<double, 4> bleu{};  // BLEU-1..4 in [0, 1]
  long candidate_length = 0;     // c, summed over the corpus
  long reference_length = 0;     // r, summed over the corpus
};

// Every function below refuses (BadArgument) an empty corpus or an
// example without references, as the toolkit asserts both.
BleuScores corpus_bleu(const std::vector<CaptionExample>& corpus);

// The ROUGE-L of one example in [0, 1]. As the toolkit splits on single
// spaces, an empty sentence counts as one empty token.
double rouge_l(const CaptionExample& example);
double corpus_rouge_l(const std::vector<CaptionExample>& corpus);

// Per-example CIDEr-D (0..10) and their mean. With a corpus of one example
// every idf is log(1) - log(1) = 0, so the score is 0 whatever the words.
std::vector<double> cider_d_scores(const std::vector<CaptionExample>& corpus);
double corpus_cider_d(const std::vector<CaptionExample>& corpus);

// METEOR's scoring over an alignment built from two of METEOR 1.5's four
// matching stages: exact words (weight 1.0), then Porter stems (weight 0.6) of
// the words still unaligned. alpha = 0.85, beta = 0.2, gamma = 0.6 (its
// English defaults); the score of each example is the best over its
// references and the corpus score is computed from the summed statistics, as
// METEOR's aggregate is. Differences from METEOR 1.5: no WordNet synonym stage
// and no paraphrase table (so "couch" never matches "sofa"), no content /
// function word weighting (delta), the Porter stemmer where METEOR uses
// Snowball's English stemmer, and a greedy alignment (each word takes the
// first free match, preferring one that extends the current chunk) where
// METEOR searches for the alignment with the fewest chunks.
struct MeteorScores {
  double score = 0;  // corpus score in [0, 1]
  std::vector<double> per_example;
  static constexpr const char* kStages = "exact+stem";
};
MeteorScores meteor_exact_stem(const std::vector<CaptionExample>& corpus);

// Porter's (1980) stemmer on one lower-case word; words that are not all
// ASCII letters, or have at most two letters, are returned unchanged.
std::string porter_stem(const std::string& word);

// All of the above in percent (x100, the scale ScanQA and the paper report)
// from raw text, tokenised with ptb_tokenize.
struct CaptionScores {
  std::array<double, 4> bleu{};
  double meteor = 0, rouge_l = 0, cider = 0;
};
struct RawCaption {
  std::string candidate;
  std::vector<std::string> references;
};
CaptionScores caption_scores(const std::vector<RawCaption>& corpus);

}  // namespace graft::metrics
