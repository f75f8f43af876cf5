#include "metrics/caption_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "common/error.h"
#include "metrics/ptb_tokenizer.h"

namespace graft::metrics {
namespace {

constexpr int kMaxOrder = 4;
using NgramCounts = std::array<std::unordered_map<std::string, int>, kMaxOrder>;

// An n-gram as one key; each token is length-prefixed so no token content
// can make two different n-grams collide.
std::string ngram_key(const Tokens& tokens, size_t begin, size_t n) {
  std::string key;
  for (size_t i = begin; i < begin + n; ++i) {
    key += std::to_string(tokens[i].size());
    key += ':';
    key += tokens[i];
  }
  return key;
}

NgramCounts count_ngrams(const Tokens& tokens) {
  NgramCounts counts;
  for (size_t n = 1; n <= kMaxOrder; ++n) {
    for (size_t i = 0; i + n <= tokens.size(); ++i) ++counts[n - 1][ngram_key(tokens, i, n)];
  }
  return counts;
}

void check_corpus(const std::vector<CaptionExample>& corpus) {
  if (corpus.empty()) throw Error(ErrorKind::BadArgument, "caption metrics need at least one example");
  for (size_t i = 0; i < corpus.size(); ++i) {
    if (corpus[i].references.empty()) {
      throw Error(ErrorKind::BadArgument,
                  "caption example " + std::to_string(i) + " has no reference", {{"field", "references"}});
    }
  }
}

}  // namespace

BleuScores corpus_bleu(const std::vector<CaptionExample>& corpus) {
  check_corpus(corpus);
  // The toolkit's guards against 0 / 0: a precision with no guesses is 1e-6
  // rather than undefined, and one with no matches is tiny but not 0.
  constexpr double kTiny = 1e-15, kSmall = 1e-9;
  std::array<double, kMaxOrder> correct{}, guess{};
  BleuScores out;
  for (const CaptionExample& example : corpus) {
    const long c = static_cast<long>(example.candidate.size());
    std::array<std::unordered_map<std::string, int>, kMaxOrder> max_reference_counts;
    long closest = -1;
    for (const Tokens& reference : example.references) {
      const long r = static_cast<long>(reference.size());
      if (closest < 0 || std::labs(r - c) < std::labs(closest - c) ||
          (std::labs(r - c) == std::labs(closest - c) && r < closest)) {
        closest = r;
      }
      const NgramCounts counts = count_ngrams(reference);
      for (int k = 0; k < kMaxOrder; ++k) {
        for (const auto& [ngram, count] : counts[k]) {
          int& best = max_reference_counts[k][ngram];
          best = std::max(best, count);
        }
      }
    }
    const NgramCounts counts = count_ngrams(example.candidate);
    for (int k = 0; k < kMaxOrder; ++k) {
      guess[k] += std::max(0L, c - k);
      for (const auto& [ngram, count] : counts[k]) {
        const auto it = max_reference_counts[k].find(ngram);
        if (it != max_reference_counts[k].end()) correct[k] += std::min(count, it->second);
      }
    }
    out.candidate_length += c;
    out.reference_length += closest;
  }
  const double ratio = (out.candidate_length + kTiny) / (out.reference_length + kSmall);
  const double brevity = ratio < 1 ? std::exp(1 - 1 / ratio) : 1.0;
  double product = 1;
  for (int n = 1; n <= kMaxOrder; ++n) {
    product *= (correct[n - 1] + kTiny) / (guess[n - 1] + kSmall);
    out.bleu[n - 1] = std::pow(product, 1.0 / n) * brevity;
  }
  return out;
}

namespace {

size_t lcs_length(const Tokens& a, const Tokens& b) {
  std::vector<size_t> row(b.size() + 1, 0);
  for (const std::string& x : a) {
    size_t diagonal = 0;  // row[j - 1] of the previous row
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = x == b[j - 1] ? diagonal + 1 : std::max(row[j], row[j - 1]);
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The toolkit splits on " ", so an empty sentence is one empty token.
Tokens as_split_on_space(const Tokens& tokens) { return tokens.empty() ? Tokens{""} : tokens; }

}  // namespace

double rouge_l(const CaptionExample& example) {
  if (example.references.empty()) {
    throw Error(ErrorKind::BadArgument, "ROUGE-L needs a reference", {{"field", "references"}});
  }
  constexpr double kBeta = 1.2;
  const Tokens candidate = as_split_on_space(example.candidate);
  double best_precision = 0, best_recall = 0;
  for (const Tokens& raw_reference : example.references) {
    const Tokens reference = as_split_on_space(raw_reference);
    const double lcs = static_cast<double>(lcs_length(reference, candidate));
    best_precision = std::max(best_precision, lcs / candidate.size());
    best_recall = std::max(best_recall, lcs / reference.size());
  }
  if (best_precision == 0 || best_recall == 0) return 0.0;
  return (1 + kBeta * kBeta) * best_precision * best_recall / (best_recall + kBeta * kBeta * best_precision);
}

double corpus_rouge_l(const std::vector<CaptionExample>& corpus) {
  check_corpus(corpus);
  double sum = 0;
  for (const CaptionExample& example : corpus) sum += rouge_l(example);
  return sum / corpus.size();
}

namespace {

struct TfIdf {
  std::array<std::unordered_map<std::string, double>, kMaxOrder> weights;
  std::array<double, kMaxOrder> norm{};
  // The toolkit counts the candidate's length as its number of bigrams (its
  // "n == 1" is the second order); kept, as it decides the length penalty.
  int length = 0;
};

TfIdf tf_idf(const Tokens& tokens, const std::unordered_map<std::string, double>& document_frequency,
             double log_corpus_size) {
  TfIdf out;
  const NgramCounts counts = count_ngrams(tokens);
  for (int k = 0; k < kMaxOrder; ++k) {
    for (const auto& [ngram, term_frequency] : counts[k]) {
      const auto it = document_frequency.find(ngram);
      const double df = it == document_frequency.end() ? 0.0 : it->second;
      const double weight = term_frequency * (log_corpus_size - std::log(std::max(1.0, df)));
      out.weights[k][ngram] = weight;
      out.norm[k] += weight * weight;
      if (k == 1) out.length += term_frequency;
    }
    out.norm[k] = std::sqrt(out.norm[k]);
  }
  return out;
}

std::array<double, kMaxOrder> cider_similarity(const TfIdf& candidate, const TfIdf& reference) {
  constexpr double kSigma = 6.0;
  const double delta = candidate.length - reference.length;
  std::array<double, kMaxOrder> value{};
  for (int k = 0; k < kMaxOrder; ++k) {
    for (const auto& [ngram, weight] : candidate.weights[k]) {
      const auto it = reference.weights[k].find(ngram);
      if (it != reference.weights[k].end()) value[k] += std::min(weight, it->second) * it->second;
    }
    if (candidate.norm[k] != 0 && reference.norm[k] != 0) value[k] /= candidate.norm[k] * reference.norm[k];
    value[k] *= std::exp(-(delta * delta) / (2 * kSigma * kSigma));
  }
  return value;
}

}  // namespace

std::vector<double> cider_d_scores(const std::vector<CaptionExample>& corpus) {
  check_corpus(corpus);
  // Document frequency: the number of examples whose reference set holds the n-gram.
  std::unordered_map<std::string, double> document_frequency;
  for (const CaptionExample& example : corpus) {
    std::unordered_map<std::string, bool> seen;
    for (const Tokens& reference : example.references) {
      for (const auto& order : count_ngrams(reference)) {
        for (const auto& entry : order) seen[entry.first] = true;
      }
    }
    for (const auto& entry : seen) document_frequency[entry.first] += 1;
  }
  const double log_corpus_size = std::log(static_cast<double>(corpus.size()));
  std::vector<double> scores;
  scores.reserve(corpus.size());
  for (const CaptionExample& example : corpus) {
    const TfIdf candidate = tf_idf(example.candidate, document_frequency, log_corpus_size);
    std::array<double, kMaxOrder> sum{};
    for (const Tokens& reference : example.references) {
      const auto similarity = cider_similarity(candidate, tf_idf(reference, document_frequency, log_corpus_size));
      for (int k = 0; k < kMaxOrder; ++k) sum[k] += similarity[k];
    }
    double mean_over_orders = 0;
    for (double s : sum) mean_over_orders += s;
    mean_over_orders /= kMaxOrder;
    scores.push_back(mean_over_orders / example.references.size() * 10.0);
  }
  return scores;
}

double corpus_cider_d(const std::vector<CaptionExample>& corpus) {
  const std::vector<double> scores = cider_d_scores(corpus);
  double sum = 0;
  for (double s : scores) sum += s;
  return sum / scores.size();
}

namespace {

struct MeteorStats {
  long candidate_length = 0, reference_length = 0;
  double weighted_matches = 0;  // each aligned pair counts its stage's weight
  long matches = 0, chunks = 0;

  MeteorStats& operator+=(const MeteorStats& other) {
    candidate_length += other.candidate_length;
    reference_length += other.reference_length;
    weighted_matches += other.weighted_matches;
    matches += other.matches;
    chunks += other.chunks;
    return *this;
  }

  double score() const {
    constexpr double kAlpha = 0.85, kBeta = 0.2, kGamma = 0.6;
    if (matches == 0) return 0.0;
    const double precision = weighted_matches / candidate_length;
    const double recall = weighted_matches / reference_length;
    const double fmean = precision * recall / (kAlpha * precision + (1 - kAlpha) * recall);
    // A candidate aligned whole, in one chunk, to a reference of its length
    // has no fragmentation, as in METEOR 1.5.
    const bool whole = matches == candidate_length && matches == reference_length && chunks == 1;
    const double fragmentation = whole ? 0.0 : static_cast<double>(chunks) / matches;
    return (1 - kGamma * std::pow(fragmentation, kBeta)) * fmean;
  }
};

MeteorStats meteor_align(const Tokens& candidate, const Tokens& reference) {
  std::vector<long> aligned_to(candidate.size(), -1);
  std::vector<bool> reference_taken(reference.size(), false);
  MeteorStats stats;
  auto stage = [&](const Tokens& c, const Tokens& r, double weight) {
    for (size_t i = 0; i < c.size(); ++i) {
      if (aligned_to[i] >= 0) continue;
      long chosen = -1;
      const long next = i > 0 && aligned_to[i - 1] >= 0 ? aligned_to[i - 1] + 1 : -1;
      if (next >= 0 && next < static_cast<long>(r.size()) && !reference_taken[next] && r[next] == c[i]) {
        chosen = next;
      }
      for (size_t j = 0; chosen < 0 && j < r.size(); ++j) {
        if (!reference_taken[j] && r[j] == c[i]) chosen = static_cast<long>(j);
      }
      if (chosen < 0) continue;
      aligned_to[i] = chosen;
      reference_taken[chosen] = true;
      stats.weighted_matches += weight;
      ++stats.matches;
    }
  };
  stage(candidate, reference, 1.0);
  auto stems = [](const Tokens& tokens) {
    Tokens out;
    for (const std::string& t : tokens) out.push_back(porter_stem(t));
    return out;
  };
  stage(stems(candidate), stems(reference), 0.6);
  for (size_t i = 0; i < candidate.size(); ++i) {
    if (aligned_to[i] < 0) continue;
    const bool continues = i > 0 && aligned_to[i - 1] >= 0 && aligned_to[i - 1] + 1 == aligned_to[i];
    if (!continues) ++stats.chunks;
  }
  stats.candidate_length = static_cast<long>(candidate.size());
  stats.reference_length = static_cast<long>(reference.size());
  return stats;
}

}  // namespace

MeteorScores meteor_exact_stem(const std::vector<CaptionExample>& corpus) {
  check_corpus(corpus);
  MeteorScores out;
  MeteorStats total;
  for (const CaptionExample& example : corpus) {
    MeteorStats best;
    double best_score = -1;
    for (const Tokens& reference : example.references) {
      const MeteorStats stats = meteor_align(example.candidate, reference);
      if (stats.score() > best_score) {
        best_score = stats.score();
        best = stats;
      }
    }
    out.per_example.push_back(best_score);
    total += best;
  }
  out.score = total.score();
  return out;
}

CaptionScores caption_scores(const std::vector<RawCaption>& raw) {
  std::vector<CaptionExample> corpus;
  corpus.reserve(raw.size());
  for (const RawCaption& item : raw) {
    CaptionExample example{ptb_tokenize(item.candidate), {}};
    for (const std::string& reference : item.references) example.references.push_back(ptb_tokenize(reference));
    corpus.push_back(std::move(example));
  }
  CaptionScores out;
  const BleuScores bleu = corpus_bleu(corpus);
  for (int k = 0; k < kMaxOrder; ++k) out.bleu[k] = 100 * bleu.bleu[k];
  out.meteor = 100 * meteor_exact_stem(corpus).score;
  out.rouge_l = 100 * corpus_rouge_l(corpus);
  out.cider = 100 * corpus_cider_d(corpus);
  return out;
}

}  // namespace graft::metrics
