#include "metrics/scanqa_metrics.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "metrics/metrics.h"

namespace graft::metrics {
namespace {

bool is_word_byte(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c >= 0x80;
}

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The share of `words` found among `among`, repeats counted as the scorer does.
double share_found(const std::vector<std::string>& words, const std::vector<std::string>& among) {
  int found = 0;
  for (const std::string& w : words) {
    if (std::find(among.begin(), among.end(), w) != among.end()) ++found;
  }
  return static_cast<double>(found) / words.size();
}

double unigram_f(const std::string& prediction, const std::string& answer) {
  const auto p = split_words(prediction), a = split_words(answer);
  if (p.empty() || a.empty()) return 0.0;
  const double precision = share_found(p, a), recall = share_found(a, p);
  return precision + recall == 0 ? 0.0 : 2 * (recall * precision) / (recall + precision);
}

}  // namespace

std::string normalize_scanqa_answer(std::string_view reply) {
  const std::string_view line = reply.substr(0, std::min(reply.find('\n'), reply.size()));
  std::string out;
  bool pending_space = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = line[i];
    const bool joins = (c == '\'' || c == '-') && i > 0 && i + 1 < line.size() &&
                       is_word_byte(line[i - 1]) && is_word_byte(line[i + 1]);
    if (is_word_byte(c) || joins) {
      if (pending_space && !out.empty()) out += ' ';
      pending_space = false;
      out += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : static_cast<char>(c);
    } else {
      pending_space = true;  // whitespace and punctuation both separate words
    }
  }
  return out;
}

bool scanqa_exact_match(const std::string& prediction, const std::vector<std::string>& answers) {
  return std::find(answers.begin(), answers.end(), prediction) != answers.end();
}

bool scanqa_refined_match(const std::string& prediction, const std::vector<std::string>& answers) {
  const std::string normalised = normalize_scanqa_answer(prediction);
  return std::any_of(answers.begin(), answers.end(),
                     [&](const std::string& answer) { return normalize_scanqa_answer(answer) == normalised; });
}

double scanqa_f_value(const std::string& prediction, const std::vector<std::string>& answers) {
  if (scanqa_exact_match(prediction, answers)) return 1.0;
  double best = 0;
  for (const std::string& answer : answers) best = std::max(best, unigram_f(prediction, answer));
  return best;
}

std::string scanqa_question_class(std::string_view q) {
  auto has = [&](std::string_view s) { return q.find(s) != std::string_view::npos; };
  if (has("Where")) return "Place";
  if (has("How many")) return "Number";
  if (has("What color") || has("What is the color")) return "Color";
  if (has("What shape") || has("What type") || has("What kind")) return "Object nature";
  if (has("What is")) return "Object";
  return "Other";
}

void ScanqaScores::add(const ScanqaItem& item) {
  const std::vector<std::string> ranked = item.predictions.empty() ? std::vector<std::string>{""} : item.predictions;
  const std::string& top = ranked.front();
  ++questions;
  top1_.push_back(scanqa_exact_match(top, item.answers) ? 1 : 0);
  top10_.push_back(std::any_of(ranked.begin(), ranked.end(),
                               [&](const std::string& p) { return scanqa_exact_match(p, item.answers); })
                       ? 1
                       : 0);
  f_.push_back(scanqa_f_value(top, item.answers));
  em_r_.push_back(scanqa_refined_match(top, item.answers) ? 1 : 0);
}

void ScanqaScores::finish() {
  if (questions == 0) return;
  top1_em = numpy_mean(top1_) * 100;
  top10_em = numpy_mean(top10_) * 100;
  f_value = numpy_mean(f_) * 100;
  em_r = numpy_mean(em_r_) * 100;
}

ScanqaReport score_scanqa(const std::vector<ScanqaItem>& items) {
  if (items.empty()) throw Error(ErrorKind::BadArgument, "no ScanQA questions to score");
  ScanqaReport report;
  std::vector<RawCaption> corpus;
  for (const ScanqaItem& item : items) {
    if (item.answers.empty()) {
      throw Error(ErrorKind::BadArgument, "question " + item.question_id + " has no answers",
                  {{"field", "answers"}, {"question_id", item.question_id}});
    }
    report.all.add(item);
    report.by_class[scanqa_question_class(item.question)].add(item);
    corpus.push_back({normalize_scanqa_answer(item.predictions.empty() ? "" : item.predictions.front()), item.answers});
  }
  report.all.finish();
  for (auto& [name, cls] : report.by_class) cls.finish();
  report.captions = caption_scores(corpus);
  return report;
}

std::string ScanqaReport::table() const {
  std::string out;
  char line[160];
  auto row = [&](const char* name, double value) {
    std::snprintf(line, sizeof line, "%-24s %8.2f\n", name, value);
    out += line;
  };
  std::snprintf(line, sizeof line, "%-24s %8d\n", "questions", all.questions);
  out += line;
  row("Top1 (EM)", all.top1_em);
  row("Top10 (EM)", all.top10_em);
  row("Top1 F-value (no lemma)", all.f_value);
  row("EM-R (normalised)", all.em_r);
  row("BLEU-1", captions.bleu[0]);
  row("BLEU-2", captions.bleu[1]);
  row("BLEU-3", captions.bleu[2]);
  row("BLEU-4", captions.bleu[3]);
  row("METEOR (exact+stem)", captions.meteor);
  row("ROUGE-L", captions.rouge_l);
  row("CIDEr", captions.cider);
  std::snprintf(line, sizeof line, "%-24s %9s %8s %8s %8s %8s\n", "class", "questions", "Top1 EM", "Top10 EM",
                "F-value", "EM-R");
  out += line;
  for (const auto& [name, cls] : by_class) {
    std::snprintf(line, sizeof line, "%-24s %9d %8.2f %8.2f %8.2f %8.2f\n", name.c_str(), cls.questions, cls.top1_em,
                  cls.top10_em, cls.f_value, cls.em_r);
    out += line;
  }
  return out;
}

}  // namespace graft::metrics
