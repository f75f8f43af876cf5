#include "eval_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "benchmark_files.h"
#include "lmms_eval_output.h"
#include "common/json_input.h"
#include "metrics/metrics.h"
#include "metrics/scanqa_metrics.h"
#include "wire/wire.h"
#include "server_client.h"

namespace graft::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr int kMaxAttempts = 8;          // per question, counting the first
constexpr double kMaxBackoffS = 8.0;     // without a Retry-After
constexpr size_t kMaxSummaryString = 120;

struct EvalQuestion {
  std::string key;  // matches a sample line to its question on resume
  std::string scene, question, question_type, ground_truth, question_id;
  std::vector<std::string> options, answers;
  std::string dataset;  // VSI-Bench's source dataset, when the file names it
  std::optional<long long> id;
};

// The perception setting of the questions' scenes as the server reports it
// (GET /v1/scenes): "setting" is ground_truth, detected, or mixed when the
// scenes differ; "scenes" maps each scene to its perception object.
json perception_of(const Options& o, const std::vector<EvalQuestion>& questions) {
  ServerClient client(o);
  const Reply list = client.get("/v1/scenes");
  json scenes = json::object();
  std::set<std::string> settings;
  if (list.status == 200 && list.body.contains("scenes")) {
    for (const json& scene : list.body["scenes"]) {
      const std::string id = scene.value("id", "");
      const bool asked = std::any_of(questions.begin(), questions.end(), [&](const EvalQuestion& q) { return q.scene == id; });
      if (!asked || !scene.contains("perception")) continue;
      scenes[id] = scene["perception"];
      settings.insert(scene["perception"].value("setting", "ground_truth"));
    }
  }
  const std::string setting = settings.empty() ? "unknown" : settings.size() == 1 ? *settings.begin() : "mixed";
  return {{"setting", setting}, {"scenes", scenes}};
}

std::vector<EvalQuestion> load_questions(const Options& o) {
  std::vector<EvalQuestion> out;
  for (const std::string& path : o.positional) {
    if (o.benchmark == "scanqa") {
      for (ScanqaQuestion& q : read_scanqa(path)) {
        out.push_back({q.question_id, q.scene_id, q.question, "", "", q.question_id, {}, std::move(q.answers), "", {}});
      }
    } else {
      for (VsibenchQuestion& q : read_vsibench(path)) {
        out.push_back({q.key(), q.scene_name, q.question, q.question_type, q.ground_truth, "", q.options, {},
                       q.dataset, q.id});
      }
    }
  }
  if (o.limit > 0 && out.size() > static_cast<size_t>(o.limit)) out.resize(o.limit);
  return out;
}

// The evidence as a line of a samples file can carry it: sizes instead of
// images, long texts and lists.
json summarize(const json& value, int depth = 0) {
  if (value.is_string()) {
    const auto& s = value.get_ref<const std::string&>();
    return s.size() <= kMaxSummaryString ? value : json(std::to_string(s.size()) + " bytes");
  }
  if (value.is_array()) return std::to_string(value.size()) + " items";
  if (!value.is_object()) return value;
  if (depth >= 2) return std::to_string(value.size()) + " members";
  json out = json::object();
  for (const auto& [key, member] : value.items()) out[key] = summarize(member, depth + 1);
  return out;
}

// The object phrases of a parsed question (the answer's evidence.question)
// that resolved to no class of the scene, qualifier objects included: the
// gaps between the question's wording and the scene's labels.
void collect_unresolved(const json& node, json& phrases) {
  if (node.is_object()) {
    if (node.contains("resolved") && node["resolved"] == false && !node.contains("room_id") &&
        node.value("head", "") != "") {
      phrases.push_back(node.value("head", ""));
    }
    for (const auto& [key, value] : node.items()) collect_unresolved(value, phrases);
  } else if (node.is_array()) {
    for (const auto& item : node) collect_unresolved(item, phrases);
  }
}

std::string answer_text(const json& answer) {
  if (answer.is_null()) return "";
  return answer.is_string() ? answer.get<std::string>() : answer.dump();
}

// Scores a sample line under the rule (again, for lines an earlier run wrote).
void rescore(const metrics::ScoringRule& rule, json& line) {
  const std::string prediction = line.value("prediction", std::string());
  if (rule.benchmark == "scanqa") {
    const std::vector<std::string> answers = line.value("answers", std::vector<std::string>{});
    const bool scored = !answers.empty();
    line["score"] = scored && metrics::scanqa_exact_match(prediction, answers) ? 1.0 : 0.0;
    line["em_r"] = scored && metrics::scanqa_refined_match(prediction, answers) ? 1.0 : 0.0;
    line["f_value"] = scored ? metrics::scanqa_f_value(prediction, answers) : 0.0;
  } else {
    line["score"] = metrics::score_answer(line["question_type"], prediction, line["ground_truth"], rule.vsibench);
  }
  line["scoring"] = rule.label();
}

// One question's sample line, scored.
json sample(const Options& o, const metrics::ScoringRule& rule, const EvalQuestion& q, size_t doc_id,
            const Reply& reply, int attempts, double client_ms) {
  json line = {{"doc_id", doc_id}, {"key", q.key}, {"scene_name", q.scene}, {"question", q.question},
               {"options", q.options}, {"status", reply.status}, {"attempts", attempts}};
  if (o.benchmark == "scanqa") {
    line["question_id"] = q.question_id;
    line["question_class"] = metrics::scanqa_question_class(q.question);
    line["answers"] = q.answers;
  } else {
    line["question_type"] = q.question_type;
    line["ground_truth"] = q.ground_truth;
  }
  std::string prediction;
  if (reply.status == 200) {
    prediction = answer_text(reply.body.value("answer", json()));
    line["module"] = reply.body.value("module", "");
    line["family"] = reply.body.value("family", "");
    line["needs_model"] = reply.body.value("needs_model", false);
    if (line["needs_model"] == true) line["needs_model_reason"] = reply.body.value("needs_model_reason", "");
    const json evidence = reply.body.value("evidence", json::object());
    json unresolved = json::array();
    collect_unresolved(evidence.value("question", json()), unresolved);
    if (!unresolved.empty()) line["unresolved"] = unresolved;
    line["evidence"] = summarize(evidence);
    line["timings_ms"] = reply.body.value("timings_ms", json::object());
  } else {
    line["error"] = error_message(reply.body);
    line["timings_ms"] = json::object();
  }
  line["timings_ms"]["client"] = client_ms;
  line["prediction"] = prediction;
  if (o.benchmark == "scanqa") line["answer_top10"] = {prediction};
  rescore(rule, line);
  return line;
}

// Asks one question, waiting out back-pressure.
Reply ask(ServerClient& client, const Options& o, const EvalQuestion& q, int& attempts) {
  const json body = answer_request(o, q.scene, q.question, q.options);
  Reply reply;
  for (attempts = 1;; ++attempts) {
    reply = client.post("/v1/answer", body);
    const bool pushed_back = reply.status == 429 || reply.status == 503;
    if (!pushed_back || attempts == kMaxAttempts) return reply;
    const double wait = reply.retry_after_s >= 0 ? reply.retry_after_s
                                                 : std::min(kMaxBackoffS, 0.25 * std::pow(2.0, attempts - 1));
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
}

// Sample lines of an earlier run that answered (status 200), by key; the file
// is rewritten with only those, so the errored ones are asked again.
std::map<std::string, json> resume(const fs::path& samples) {
  std::map<std::string, json> kept;
  if (!fs::exists(samples)) return kept;
  for (json& line : read_records(samples.string())) {
    if (line.is_object() && line.value("status", 0) == 200 && line.contains("key") && line["key"].is_string()) {
      const std::string key = line["key"];  // read before the move: json's operator= takes its argument by value
      kept[key] = std::move(line);
    }
  }
  std::ofstream rewrite(samples, std::ios::trunc);
  for (const auto& [key, line] : kept) rewrite << line.dump() << "\n";
  return kept;
}

class Progress {
 public:
  Progress(size_t total, size_t already) : total_(total), done_(already), already_(already), start_(Clock::now()) {}

  void completed(bool errored) {
    ++done_;
    errors_ += errored ? 1 : 0;
    const auto now = Clock::now();
    if (done_ < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0 ? (done_ - already_) / seconds : 0;
    const double eta = rate > 0 ? (total_ - done_) / rate : 0;
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu  %.1f q/s  ETA %.0f s  errors %d ", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done_, total_, rate, eta, errors_);
    if (done_ == total_) std::fputc('\n', stderr);
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  size_t asked() const { return done_ - already_; }

 private:
  size_t total_, done_, already_;
  int errors_ = 0;
  Clock::time_point start_, last_;
};

json prefixed_metrics(const json& metrics) {
  json out = json::object();
  for (const auto& [key, value] : metrics.items()) out[key + ",none"] = value;
  return out;
}

// Scores every line; writes the table to stdout and returns the results document.
json score(const Options& o, const std::vector<json>& lines, json& legacy_report) {
  if (o.benchmark == "scanqa") {
    std::vector<metrics::ScanqaItem> items;
    for (const json& line : lines) {
      items.push_back({line["question_id"], line["question"], line["answers"],
                       line.value("answer_top10", std::vector<std::string>{line.value("prediction", "")})});
    }
    const metrics::ScanqaReport report = metrics::score_scanqa(items);
    std::cout << report.table();
    json fraction = wire::to_json(report), percent = fraction;
    for (auto& [key, value] : fraction.items()) {
      if (value.is_number_float()) value = value.get<double>() / 100;
    }
    fraction.erase("classes");
    percent.erase("classes");
    legacy_report = wire::to_json(report);
    return {{"results", {{"scanqa", prefixed_metrics(fraction)}}},
            {"results_percent", {{"scanqa", prefixed_metrics(percent)}}},
            {"classes", wire::to_json(report)["classes"]}};
  }
  metrics::Scoreboard board;
  // Coverage and precision count as answered what the server answered itself.
  for (const json& line : lines) {
    const bool answered = line.value("status", 0) == 200 && !line.value("needs_model", false);
    board.add(line["question_type"], line["score"], answered);
  }
  std::cout << board.table();
  legacy_report = wire::to_json(board);
  return {{"results", {{"vsibench", prefixed_metrics(wire::lmms_eval_metrics(board, 1))}}},
          {"results_percent", {{"vsibench", prefixed_metrics(wire::lmms_eval_metrics(board, 100))}}},
          {"tasks", wire::to_json(board)["tasks"]}};
}

// The run as lmms-eval writes one: each question's document as VSI-Bench's
// dataset has it (its id, else the question's place in the run).
LmmsEvalRun lmms_eval_run(const Options& o, const metrics::ScoringRule& rule,
                          const std::vector<EvalQuestion>& questions, const std::vector<json>& lines) {
  LmmsEvalRun run;
  run.model = o.model.empty() ? "graft_" + o.method + "_" + o.backbone : o.model;
  run.rule = &rule;
  run.config = {{"model", run.model},
                {"model_args", "server=" + o.server + ",backbone=" + o.backbone + ",routing=" + o.routing +
                                   ",method=" + o.method + ",k=" + std::to_string(o.k)},
                {"batch_size", o.concurrency},
                {"limit", o.limit > 0 ? json(o.limit) : json(nullptr)},
                {"bootstrap_iters", 0},
                {"gen_kwargs", ""}};
  for (size_t i = 0; i < questions.size(); ++i) {
    const EvalQuestion& q = questions[i];
    const auto doc = vsibench_document(q.id ? *q.id : static_cast<long long>(i), q.dataset, q.scene, q.question_type,
                                       q.question, q.options, q.ground_truth);
    run.samples.push_back({doc, lines[i].value("prediction", std::string()), lines[i]["score"].get<double>()});
  }
  return run;
}

void write_json(const fs::path& path, const json& value) {
  std::ofstream out(path);
  out << value.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

int run_eval(const Options& given) {
  Options o = given;
  if (o.benchmark.empty()) o.benchmark = "vsibench";
  if (o.positional.empty()) usage_error("eval needs at least one questions file");
  o.raw_json = true;  // the evidence, for the samples' summary
  const metrics::ScoringRule& rule = scoring_rule_of(o);
  if (o.output_format == "lmms-eval" && o.benchmark != "vsibench") {
    usage_error("--output-format lmms-eval writes VSI-Bench runs only (lmms-eval has no ScanQA task)");
  }
  if (o.output_format == "lmms-eval" && o.output.empty()) usage_error("--output-format lmms-eval needs --output DIR");
  const std::vector<EvalQuestion> questions = load_questions(o);

  const fs::path samples_path = o.output.empty() ? fs::path() : fs::path(o.output) / ("samples_" + o.benchmark + ".jsonl");
  std::map<std::string, json> done;
  if (!o.output.empty()) {
    fs::create_directories(o.output);
    done = resume(samples_path);
  }
  std::vector<size_t> pending;
  for (size_t i = 0; i < questions.size(); ++i) {
    if (!done.count(questions[i].key)) pending.push_back(i);
  }
  if (!done.empty()) std::cerr << "resuming: " << questions.size() - pending.size() << " answered before\n";

  std::ofstream samples_out;
  if (!o.output.empty()) samples_out.open(samples_path, std::ios::app);
  std::mutex mutex;  // guards done, samples_out, progress, fatal
  Progress progress(questions.size(), questions.size() - pending.size());
  std::atomic<size_t> next{0};
  std::string fatal;  // an unreachable server or a question file at fault: the run stops
  auto ask_pending = [&](ServerClient& client) {
    for (size_t n; (n = next++) < pending.size();) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!fatal.empty()) return;
      }
      const EvalQuestion& q = questions[pending[n]];
      const auto start = Clock::now();
      int attempts = 0;
      const Reply reply = ask(client, o, q, attempts);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      if (reply.status == 0) throw std::runtime_error(error_message(reply.body));
      json line = sample(o, rule, q, pending[n], reply, attempts, ms);
      std::lock_guard<std::mutex> lock(mutex);
      if (samples_out.is_open()) samples_out << line.dump() << "\n" << std::flush;
      progress.completed(reply.status != 200);
      done[q.key] = std::move(line);
    }
  };
  auto worker = [&] {
    try {
      ServerClient client(o);
      ask_pending(client);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (fatal.empty()) fatal = e.what();
    }
  };
  std::vector<std::thread> workers;
  const size_t threads = std::min<size_t>(o.concurrency, std::max<size_t>(pending.size(), 1));
  for (size_t t = 0; t < threads; ++t) workers.emplace_back(worker);
  for (auto& t : workers) t.join();
  if (!fatal.empty()) {
    std::fprintf(stderr, "\ngraft: %s\n", fatal.c_str());
    return 1;
  }

  std::vector<json> lines;
  int errors = 0, needs_model = 0;
  std::map<std::string, int> unresolved;  // phrase -> questions naming it
  for (const EvalQuestion& q : questions) {
    json& line = done.at(q.key);
    rescore(rule, line);  // an earlier run may have scored under another rule
    errors += line.value("status", 0) != 200 ? 1 : 0;
    needs_model += line.value("needs_model", false) ? 1 : 0;
    for (const json& phrase : line.value("unresolved", json::array())) ++unresolved[phrase.get<std::string>()];
    lines.push_back(line);
  }
  json legacy;
  json results = score(o, lines, legacy);
  const double seconds = progress.seconds();
  const double rate = seconds > 0 ? progress.asked() / seconds : 0;
  std::cout << questions.size() << " questions (" << progress.asked() << " asked now) in " << seconds << " s, "
            << rate << " q/s at concurrency " << o.concurrency << "; " << needs_model
            << " needed a model (scored 0), " << errors << " errors\n";
  std::cout << "unresolved phrases (" << unresolved.size() << "):";
  for (const auto& [phrase, n] : unresolved) std::cout << " '" << phrase << "' x" << n;
  std::cout << "\n";
  const json perception = perception_of(o, questions);
  std::cout << "perception: " << perception["setting"].get<std::string>() << "\n";
  const json config = {{"server", o.server},           {"backbone", o.backbone}, {"routing", o.routing},
                       {"method", o.method},           {"k", o.k},               {"concurrency", o.concurrency},
                       {"questions", o.positional},    {"perception", perception["setting"]}};
  if (!o.output.empty()) {
    results["n-samples"] = {{o.benchmark, {{"original", questions.size()}, {"effective", questions.size()}}}};
    results["config"] = config;
    results["scoring"] = wire::to_json(rule);
    results["graft"] = {{"errors", errors}, {"needs_model", needs_model}, {"seconds", seconds},
                        {"asked", progress.asked()}, {"questions_per_second", rate},
                        {"unresolved_phrases", unresolved}, {"perception", perception["scenes"]}};
    write_json(fs::path(o.output) / "results.json", results);
    std::cerr << "results in " << (fs::path(o.output) / "results.json").string() << " and " << samples_path.string()
              << "\n";
  }
  if (o.output_format == "lmms-eval") {
    const LmmsEvalFiles files = write_lmms_eval(o.output, lmms_eval_run(o, rule, questions, lines));
    std::cerr << "lmms-eval files: " << files.results.string() << " and " << files.samples.string() << "\n";
  }
  if (!o.report.empty()) {
    legacy["scoring"] = wire::to_json(rule);
    legacy["backbone"] = o.backbone;
    legacy["routing"] = o.routing;
    legacy["method"] = o.method;
    legacy["perception"] = perception;
    legacy["needs_model"] = needs_model;
    legacy["errors"] = errors;
    legacy["unresolved_phrases"] = unresolved;
    legacy["seconds"] = seconds;
    legacy["answers"] = lines;
    write_json(o.report, legacy);
    std::cerr << "report written to " << o.report << "\n";
  }
  return errors > 0 ? 1 : 0;
}

}  // namespace graft::cli
