#include "lmms_eval_output.h"

#include <openssl/sha.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>

#include "metrics/metrics.h"
#include "wire/wire.h"

namespace graft::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// vsibench's metric list, in its task file's order.
const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {
      "vsibench_overall",           "obj_appearance_order_accuracy", "object_abs_distance_mra",
      "object_counting_mra",        "object_rel_distance_accuracy",  "object_size_estimation_mra",
      "room_size_estimation_mra",   "route_planning_accuracy",       "object_rel_direction_accuracy"};
  return names;
}

std::string sha256_hex(const std::string& text) {
  std::array<unsigned char, SHA256_DIGEST_LENGTH> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest.data());
  std::string out;
  char hex[3];
  for (unsigned char byte : digest) {
    std::snprintf(hex, sizeof hex, "%02x", byte);
    out += hex;
  }
  return out;
}

// lmms-eval names a model's folder by the last two parts of its name.
std::string sanitized_model(const std::string& model) {
  std::string name = model;
  const size_t last = name.rfind('/');
  if (last != std::string::npos && last > 0) {
    const size_t before = name.rfind('/', last - 1);
    if (before != std::string::npos) name = name.substr(before + 1);
  }
  std::string out;
  bool in_run = false;
  for (char c : name) {
    const bool bad = std::string_view("\"<>:/|\\?*[]").find(c) != std::string_view::npos;
    if (bad && !in_run) out += "__";
    if (!bad) out += c;
    in_run = bad;
  }
  return out;
}

// The document as vsibench's process_results leaves it: the prediction and
// the per-answer metric added.
ordered_json processed(const LmmsEvalRun::Sample& s) {
  ordered_json doc = s.doc;
  doc["prediction"] = s.prediction;
  const bool numeric = metrics::question_type(doc.value("question_type", std::string())).kind ==
                       metrics::AnswerKind::Numeric;
  doc[numeric ? "MRA:.5:.95:.05" : "accuracy"] = s.score;
  return doc;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

ordered_json vsibench_document(long long id, const std::string& dataset, const std::string& scene_name,
                               const std::string& question_type, const std::string& question,
                               const std::vector<std::string>& options, const std::string& ground_truth) {
  return {{"id", id},
          {"dataset", dataset},
          {"scene_name", scene_name},
          {"question_type", question_type},
          {"question", question},
          {"options", options},
          {"ground_truth", ground_truth}};
}

std::string lmms_eval_date_id(long long unix_seconds) {
  const std::time_t singapore = static_cast<std::time_t>(unix_seconds + 8 * 3600);
  std::tm parts{};
  gmtime_r(&singapore, &parts);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d_%H%M%S", &parts);
  return text;
}

LmmsEvalFiles write_lmms_eval(const fs::path& dir, const LmmsEvalRun& run) {
  if (!run.rule || run.rule->benchmark != "vsibench") {
    throw std::runtime_error("lmms-eval's files are written for VSI-Bench runs only (lmms-eval has no ScanQA task)");
  }
  const std::string date_id = lmms_eval_date_id(std::time(nullptr));
  const fs::path folder = dir / sanitized_model(run.model);
  fs::create_directories(folder);
  LmmsEvalFiles files{folder / (date_id + "_results.json"), folder / (date_id + "_samples_vsibench.jsonl")};

  metrics::Scoreboard board;
  std::string samples_text, hashes;
  for (size_t i = 0; i < run.samples.size(); ++i) {
    const LmmsEvalRun::Sample& s = run.samples[i];
    board.add(s.doc.value("question_type", std::string()), s.score, !s.prediction.empty());
    const ordered_json doc = processed(s);
    const std::string doc_hash = sha256_hex(doc.dump(2));
    hashes += "sample_" + std::to_string(i) + doc_hash;
    ordered_json line = {{"doc_id", i},
                         {"target", s.doc.value("ground_truth", std::string())},
                         {"filtered_resps", s.prediction},
                         {"token_counts", json::array({nullptr})},
                         {"doc_hash", doc_hash},
                         {"input", s.doc.value("question", std::string())}};
    for (const std::string& name : metric_names()) line[name] = doc;
    samples_text += line.dump() + "\n";
  }
  write_text(files.samples, samples_text);

  // Each aggregate rounded to 6 digits as vsibench's aggregators return it;
  // its custom aggregations have no bootstrap, so lmms-eval writes "N/A".
  const json values = wire::lmms_eval_metrics(board, 1);
  ordered_json task = {{"alias", "vsibench"}};
  json higher = json::object();
  ordered_json metric_list = ordered_json::array();
  for (const std::string& name : metric_names()) {
    if (!values.contains(name)) continue;  // a task without questions
    task[name + ",none"] = metrics::lmms_eval_rounded(values[name].get<double>());
    task[name + "_stderr,none"] = "N/A";
    task[name + "_stderr_clt,none"] = "N/A";
    task[name + "_stderr_clustered,none"] = "N/A";
    higher[name] = true;
    metric_list.push_back(
        {{"metric", name}, {"aggregation", "vsibench_aggregate_" + name}, {"higher_is_better", true}});
  }
  task["samples"] = run.samples.size();
  const json scoring = wire::to_json(*run.rule);
  ordered_json results = {
      {"results", {{"vsibench", task}}},
      {"groups", json::object()},
      {"group_subtasks", {{"vsibench", json::array()}}},
      {"configs",
       {{"vsibench",
         {{"task", "vsibench"},
          {"dataset_path", "nyu-visionx/VSI-Bench"},
          {"test_split", "test"},
          {"output_type", "generate_until"},
          {"doc_to_target", "ground_truth"},
          {"metric_list", metric_list},
          {"metadata", {{"version", 0.0}, {"graft_scoring", scoring}}}}}}},
      {"versions", {{"vsibench", 0.0}}},
      {"n-shot", {{"vsibench", 0}}},
      {"higher_is_better", {{"vsibench", higher}}},
      {"n-samples", {{"vsibench", {{"original", run.samples.size()}, {"effective", run.samples.size()}}}}},
      {"config", run.config},
      {"git_hash", nullptr},
      {"date", date_id},
      {"task_hashes", {{"vsibench", sha256_hex(hashes)}}},
      {"graft_scoring", scoring},
  };
  write_text(files.results, results.dump(2) + "\n");
  return files;
}

}  // namespace graft::cli
