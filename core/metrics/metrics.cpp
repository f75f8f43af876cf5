#include "metrics/metrics.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/error.h"

namespace graft::metrics {
namespace {

const std::vector<QuestionType>& question_types() {
  static const std::vector<QuestionType> types = {
      {"object_counting", "object_counting", AnswerKind::Numeric},
      {"object_abs_distance", "object_abs_distance", AnswerKind::Numeric},
      {"object_size_estimation", "object_size_estimation", AnswerKind::Numeric},
      {"room_size_estimation", "room_size_estimation", AnswerKind::Numeric},
      {"object_rel_distance", "object_rel_distance", AnswerKind::MultipleChoice},
      {"object_rel_direction_easy", "object_rel_direction", AnswerKind::MultipleChoice},
      {"object_rel_direction_medium", "object_rel_direction", AnswerKind::MultipleChoice},
      {"object_rel_direction_hard", "object_rel_direction", AnswerKind::MultipleChoice},
      {"route_planning", "route_planning", AnswerKind::MultipleChoice},
      {"obj_appearance_order", "obj_appearance_order", AnswerKind::MultipleChoice},
  };
  return types;
}

}  // namespace

AnswerKind task_kind(const std::string& task) {
  for (const QuestionType& type : question_types()) {
    if (type.task == task) return type.kind;
  }
  return AnswerKind::MultipleChoice;
}

const QuestionType& question_type(const std::string& name) {
  for (const QuestionType& type : question_types()) {
    if (type.name == name) return type;
  }
  std::string known;
  for (const QuestionType& type : question_types()) known += (known.empty() ? "" : ", ") + type.name;
  throw Error(ErrorKind::BadArgument, "unknown question_type '" + name + "'; known: " + known,
              {{"field", "question_type"}, {"question_type", name}});
}

const std::vector<std::string>& benchmark_tasks() {
  static const std::vector<std::string> tasks = [] {
    std::vector<std::string> out;
    for (const QuestionType& type : question_types()) {
      if (out.empty() || out.back() != type.task) out.push_back(type.task);
    }
    return out;
  }();
  return tasks;
}

namespace {

// The characters Python's str.strip() and float() take for whitespace, in ASCII.
bool is_python_space(unsigned char c) { return c == ' ' || (c >= '\t' && c <= '\r') || (c >= 0x1c && c <= 0x1f); }

std::string_view strip_python_space(std::string_view t) {
  while (!t.empty() && is_python_space(t.front())) t.remove_prefix(1);
  while (!t.empty() && is_python_space(t.back())) t.remove_suffix(1);
  return t;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

char ascii_lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string ascii_lowered(std::string_view t) {
  std::string out(t);
  for (char& c : out) c = ascii_lower(c);
  return out;
}

// Copies a run of digits with single '_' between them (Python's grouping)
// from t at i into out; false when the run is empty or badly grouped.
bool take_digits(std::string_view t, size_t& i, std::string& out) {
  const size_t begin = i;
  while (i < t.size()) {
    if (is_digit(t[i])) {
      out += t[i++];
    } else if (t[i] == '_' && i > begin && i + 1 < t.size() && is_digit(t[i - 1]) && is_digit(t[i + 1])) {
      ++i;
    } else {
      break;
    }
  }
  return i > begin;
}

// English number words as current lmms-eval sums them.
std::optional<int> number_word(std::string_view word) {
  static const std::map<std::string_view, int> words = {
      {"zero", 0},     {"one", 1},        {"two", 2},        {"three", 3},     {"four", 4},     {"five", 5},
      {"six", 6},      {"seven", 7},      {"eight", 8},      {"nine", 9},      {"ten", 10},     {"eleven", 11},
      {"twelve", 12},  {"thirteen", 13},  {"fourteen", 14},  {"fifteen", 15},  {"sixteen", 16}, {"seventeen", 17},
      {"eighteen", 18}, {"nineteen", 19}, {"twenty", 20},    {"thirty", 30},   {"forty", 40},   {"fifty", 50},
      {"sixty", 60},   {"seventy", 70},   {"eighty", 80},    {"ninety", 90},   {"hundred", 100}, {"thousand", 1000}};
  const auto it = words.find(word);
  if (it == words.end()) return std::nullopt;
  return it->second;
}

// The first "-?digits(.digits)?" in t: its place and value.
std::optional<std::pair<size_t, double>> first_decimal(std::string_view t) {
  for (size_t i = 0; i < t.size(); ++i) {
    if (!is_digit(t[i])) continue;
    const size_t begin = i > 0 && t[i - 1] == '-' ? i - 1 : i;
    size_t end = i;
    while (end < t.size() && is_digit(t[end])) ++end;
    if (end + 1 < t.size() && t[end] == '.' && is_digit(t[end + 1])) {
      for (++end; end < t.size() && is_digit(t[end]);) ++end;
    }
    double value = 0;
    std::from_chars(t.data() + (t[begin] == '-' ? begin + 1 : begin), t.data() + end, value);
    return std::make_pair(begin, t[begin] == '-' ? -value : value);
  }
  return std::nullopt;
}

// Current lmms-eval's reading: lower-cased, the first decimal or the first
// run of number words ("and" skipped inside a run), whichever starts first.
std::optional<double> first_number_or_words(const std::string& answer) {
  const std::string s = ascii_lowered(strip_python_space(answer));
  const auto decimal = first_decimal(s);
  std::optional<size_t> run_start;
  long long total = 0, current = 0;
  for (size_t i = 0; i < s.size();) {
    if (s[i] < 'a' || s[i] > 'z') {
      ++i;
      continue;
    }
    const size_t begin = i;
    while (i < s.size() && s[i] >= 'a' && s[i] <= 'z') ++i;
    const std::string_view word(s.data() + begin, i - begin);
    const auto value = number_word(word);
    if (!run_start) {
      if (!value) continue;
      run_start = begin;
    } else if (word == "and") {
      continue;
    } else if (!value) {
      break;
    }
    if (*value == 100) {
      current = std::max(current, 1LL) * 100;
    } else if (*value == 1000) {
      total += std::max(current, 1LL) * 1000;
      current = 0;
    } else {
      current += *value;
    }
  }
  if (decimal && (!run_start || decimal->first < *run_start)) return decimal->second;
  if (!run_start) return std::nullopt;
  return static_cast<double>(total + current);
}

// The ten thresholds 1 - theta, theta as numpy.linspace(.5, .95, 10) computes
// it: i * ((.95 - .5) / 9) + .5, the last one .95 itself.
const std::vector<double>& mra_thresholds() {
  static const std::vector<double> thresholds = [] {
    const double start = .5, stop = .95;
    const double step = (stop - start) / 9;
    std::vector<double> out;
    for (int i = 0; i < 10; ++i) out.push_back(1 - (i == 9 ? stop : i * step + start));
    return out;
  }();
  return thresholds;
}

// numpy's pairwise summation of a float64 array (what pandas' mean sums with):
// below 8 in order, up to 128 in eight interleaved partial sums, else halves.
double pairwise_sum(const double* a, size_t n) {
  if (n < 8) {
    double sum = 0.;
    for (size_t i = 0; i < n; ++i) sum += a[i];
    return sum;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    size_t i = 8;
    for (; i < n - n % 8; i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    }
    double sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) sum += a[i];
    return sum;
  }
  size_t half = n / 2;
  half -= half % 8;
  return pairwise_sum(a, half) + pairwise_sum(a + half, n - half);
}

}  // namespace

double numpy_mean(const std::vector<double>& values) {
  return pairwise_sum(values.data(), values.size()) / values.size();
}

double lmms_eval_rounded(double x) {
  // Both print the exactly rounded decimal; reading it back gives Python's float.
  char text[64];
  std::snprintf(text, sizeof text, "%.6f", x);
  return std::strtod(text, nullptr);
}

double mean_relative_accuracy(double prediction, double truth) {
  const double relative = std::abs(prediction - truth) / truth;
  int passed = 0;
  for (double threshold : mra_thresholds()) passed += relative <= threshold ? 1 : 0;
  return passed / 10.0;
}

std::string first_word(const std::string& text) {
  std::string_view word(text);
  word = word.substr(0, word.find(' '));
  while (!word.empty() && word.back() == '.') word.remove_suffix(1);
  return std::string(strip_python_space(word));
}

std::optional<double> python_float(std::string_view text) {
  const std::string_view t = strip_python_space(text);
  size_t i = 0;
  const bool negative = i < t.size() && t[i] == '-';
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  const std::string word = ascii_lowered(t.substr(i));
  if (word == "inf" || word == "infinity") return negative ? -INFINITY : INFINITY;
  if (word == "nan") return NAN;
  std::string plain;
  const bool whole = take_digits(t, i, plain);
  bool fraction = false;
  if (i < t.size() && t[i] == '.') {
    plain += t[i++];
    fraction = i < t.size() && is_digit(t[i]) && take_digits(t, i, plain);
  }
  if (!whole && !fraction) return std::nullopt;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    plain += t[i++];
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) plain += t[i++];
    if (!take_digits(t, i, plain)) return std::nullopt;
  }
  if (i != t.size()) return std::nullopt;
  double value = 0;
  const auto [end, error] = std::from_chars(plain.data(), plain.data() + plain.size(), value);
  // Out of range: Python rounds to inf or 0 where from_chars refuses.
  if (error == std::errc::result_out_of_range) value = std::strtod(plain.c_str(), nullptr);
  else if (error != std::errc() || end != plain.data() + plain.size()) return std::nullopt;
  return negative ? -value : value;
}

std::optional<double> read_number(const std::string& answer, VsibenchRule rule) {
  return rule == VsibenchRule::Reference ? python_float(first_word(answer)) : first_number_or_words(answer);
}

double score_answer(const std::string& type_name, const std::string& prediction,
                    const std::string& ground_truth, VsibenchRule rule) {
  const QuestionType& type = question_type(type_name);
  if (type.kind == AnswerKind::Numeric) {
    const auto truth = python_float(ground_truth);
    if (!truth || !std::isfinite(*truth)) {
      throw Error(ErrorKind::BadArgument,
                  "ground_truth '" + ground_truth + "' of a " + type_name + " question is not a number",
                  {{"field", "ground_truth"}});
    }
    const auto predicted = read_number(prediction, rule);
    if (!predicted) return 0.0;
    // The reference divides by the truth and fails on zero once it has a number.
    if (*truth == 0) {
      throw Error(ErrorKind::BadArgument,
                  "ground_truth of a " + type_name + " question is 0, which MRA cannot score (it divides by it)",
                  {{"field", "ground_truth"}});
    }
    return mean_relative_accuracy(*predicted, *truth);
  }
  if (strip_python_space(ground_truth).empty()) {
    throw Error(ErrorKind::BadArgument,
                "ground_truth of a " + type_name + " question is empty", {{"field", "ground_truth"}});
  }
  return ascii_lowered(first_word(prediction)) == ascii_lowered(ground_truth) ? 1.0 : 0.0;
}

void Scoreboard::add(const std::string& type_name, double score, bool answered) {
  question_type(type_name);  // rejects unknown types
  if (!(score >= 0.0 && score <= 1.0)) {
    throw Error(ErrorKind::BadArgument, "a question score must be in [0, 1], got " + std::to_string(score),
                {{"field", "score"}});
  }
  Scores& scores = by_type_[type_name];
  scores.all.push_back(score);
  if (answered) {
    scores.answered_total += score;
    ++scores.answered;
  }
}

double Scoreboard::add_answer(const std::string& type_name, const std::string& prediction,
                              const std::string& ground_truth, VsibenchRule rule) {
  const double score = score_answer(type_name, prediction, ground_truth, rule);
  add(type_name, score, !prediction.empty());
  return score;
}

std::optional<TaskScore> Scoreboard::task(const std::string& task_name) const {
  TaskScore result;
  result.task = task_name;
  double variant_sum = 0, answered_sum = 0;
  int variant_count = 0;
  // The reference sums the relative-direction variants easy, medium, hard.
  for (const QuestionType& type : question_types()) {
    if (type.task != task_name) continue;
    auto it = by_type_.find(type.name);
    if (it == by_type_.end()) continue;
    const double mean = numpy_mean(it->second.all);
    // Every variant weighs the same, however many questions it has.
    variant_sum += mean;
    ++variant_count;
    result.questions += static_cast<int>(it->second.all.size());
    result.answered += it->second.answered;
    answered_sum += it->second.answered_total;
    if (type.name != task_name) result.variants[type.name] = mean * 100.;
  }
  if (variant_count == 0) return std::nullopt;
  result.fraction = variant_sum / variant_count;
  result.score = result.fraction * 100.;
  if (result.answered > 0) result.precision = 100.0 * answered_sum / result.answered;
  return result;
}

std::vector<TaskScore> Scoreboard::tasks() const {
  std::vector<TaskScore> out;
  for (const std::string& name : benchmark_tasks()) {
    if (auto t = task(name)) out.push_back(*t);
  }
  return out;
}

std::optional<double> Scoreboard::overall_fraction() const {
  // The reference's order: tasks by their first question type's name, as
  // pandas groups them, the relative-direction task (its variants popped and
  // merged) last.
  std::vector<std::string> order;
  bool direction = false;
  for (const auto& [type_name, scores] : by_type_) {
    const std::string& task_name = question_type(type_name).task;
    if (task_name == "object_rel_direction") direction = true;
    else order.push_back(task_name);
  }
  if (direction) order.push_back("object_rel_direction");
  if (order.empty()) return std::nullopt;
  double sum = 0;
  for (const std::string& name : order) sum += task(name)->fraction;
  return sum / order.size();
}

std::optional<double> Scoreboard::overall() const {
  const auto fraction = overall_fraction();
  if (!fraction) return std::nullopt;
  return *fraction * 100.;
}

int Scoreboard::questions() const {
  int n = 0;
  for (const auto& [type, scores] : by_type_) n += static_cast<int>(scores.all.size());
  return n;
}

int Scoreboard::answered() const {
  int n = 0;
  for (const auto& [type, scores] : by_type_) n += scores.answered;
  return n;
}

std::string Scoreboard::table() const {
  std::string out;
  char line[160];
  auto row = [&](const std::string& name, const std::string& count, const std::string& score,
                 const std::string& answered = "", const std::string& coverage = "",
                 const std::string& precision = "") {
    std::snprintf(line, sizeof line, "%-32s %9s %7s %8s %8s %9s", name.c_str(), count.c_str(), score.c_str(),
                  answered.c_str(), coverage.c_str(), precision.c_str());
    std::string text = line;
    text.erase(text.find_last_not_of(' ') + 1);
    out += text + "\n";
  };
  auto percent = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", x);
    return std::string(buffer);
  };
  row("task", "questions", "score", "answered", "coverage", "precision");
  for (const TaskScore& t : tasks()) {
    row(t.task, std::to_string(t.questions), percent(t.score), std::to_string(t.answered), percent(t.coverage()),
        t.precision ? percent(*t.precision) : "-");
    for (const auto& [variant, score] : t.variants) row("  " + variant, "", percent(score));
  }
  const auto all = overall();
  row("overall", std::to_string(questions()), all ? percent(*all) : "-", std::to_string(answered()));
  return out;
}

}  // namespace graft::metrics
