// graft: the command-line client of a running GraFT server.
//   graft ask --scene ID [--option "A. left"]... "question"
//   graft eval [--report FILE] [--limit N] QUESTIONS.json|jsonl...
// Common flags: --server URL (default $GRAFT_SERVER or http://127.0.0.1:8080),
// --backbone rules|mllm, --routing rules|model, --method NAME, --k N.
#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "metrics/metrics.h"

namespace {

using nlohmann::json;

const char* kUsage =
    "usage: graft ask --scene ID [--option TEXT]... [flags] \"question\"\n"
    "       graft eval [--report FILE] [--limit N] [flags] QUESTIONS.json|.jsonl...\n"
    "flags: --server URL  --backbone rules|mllm  --routing rules|model\n"
    "       --method graft|serialized_graph|video|tools|bev|ego  --k N  --timeout S\n";

struct Options {
  std::string command;
  std::string server = std::getenv("GRAFT_SERVER") ? std::getenv("GRAFT_SERVER") : "http://127.0.0.1:8080";
  std::string scene, backbone = "rules", routing = "rules", method = "graft", report;
  std::vector<std::string> options, positional;
  int k = 0, limit = 0, timeout_s = 120;
  bool raw_json = false;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "graft: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

int to_int(const std::string& flag, const std::string& value) {
  try {
    size_t used = 0;
    const int n = std::stoi(value, &used);
    if (used == value.size() && n >= 0) return n;
  } catch (const std::exception&) {
  }
  usage_error(flag + " needs a non-negative integer, got '" + value + "'");
}

Options parse_args(int argc, char** argv) {
  if (argc < 2) usage_error("no command");
  Options o;
  o.command = argv[1];
  if (o.command == "-h" || o.command == "--help") {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  if (o.command != "ask" && o.command != "eval") usage_error("unknown command '" + o.command + "'");
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--server") o.server = value();
    else if (arg == "--scene") o.scene = value();
    else if (arg == "--option") o.options.push_back(value());
    else if (arg == "--backbone") o.backbone = value();
    else if (arg == "--routing") o.routing = value();
    else if (arg == "--method") o.method = value();
    else if (arg == "--report") o.report = value();
    else if (arg == "--k") o.k = to_int(arg, value());
    else if (arg == "--limit") o.limit = to_int(arg, value());
    else if (arg == "--timeout") o.timeout_s = to_int(arg, value());
    else if (arg == "--json") o.raw_json = true;
    else if (arg.rfind("--", 0) == 0) usage_error("unknown flag " + arg);
    else o.positional.push_back(arg);
  }
  return o;
}

class ServerClient {
 public:
  explicit ServerClient(const Options& o) : client_(o.server) {
    if (!client_.is_valid()) usage_error("bad --server URL '" + o.server + "'");
    client_.set_read_timeout(o.timeout_s, 0);
    client_.set_keep_alive(true);
    client_.set_tcp_nodelay(true);  // headers and body go in two writes: no Nagle delay
  }

  // Returns the HTTP status and the JSON body; status 0 when the server is unreachable.
  std::pair<int, json> post(const std::string& path, const json& body) {
    auto res = client_.Post(path.c_str(), body.dump(), "application/json");
    if (!res) return {0, {{"error", {{"message", "cannot reach the server: " + httplib::to_string(res.error())}}}}};
    return {res->status, json::parse(res->body, nullptr, false)};
  }

 private:
  httplib::Client client_;
};

json answer_request(const Options& o, const std::string& scene, const std::string& question,
                    const json& options, bool include_evidence) {
  json body = {{"scene_id", scene}, {"question", question}, {"backbone", o.backbone},
               {"routing", o.routing}, {"method", o.method}, {"include_evidence", include_evidence}};
  if (!options.empty()) body["options"] = options;
  if (o.k > 0) body["k"] = o.k;
  return body;
}

std::string error_message(const json& body) {
  if (body.is_object() && body.contains("error")) return body["error"].value("message", body.dump());
  return body.dump();
}

int ask(const Options& o) {
  if (o.scene.empty()) usage_error("ask needs --scene ID");
  if (o.positional.size() != 1) usage_error("ask needs exactly one question");
  ServerClient client(o);
  const auto [status, body] = client.post("/v1/answer", answer_request(o, o.scene, o.positional[0], o.options, o.raw_json));
  if (status != 200) {
    std::fprintf(stderr, "graft: %s%s\n", status ? ("HTTP " + std::to_string(status) + ": ").c_str() : "",
                 error_message(body).c_str());
    return 1;
  }
  if (o.raw_json) {
    std::cout << body.dump(2) << "\n";
    return 0;
  }
  if (body.value("needs_model", false)) {
    std::cout << "needs a model (" << body.value("family", "") << ", module " << body.value("module", "")
              << "): " << body.value("needs_model_reason", "") << "; rerun with --backbone mllm\n";
  } else {
    std::cout << body.value("answer_text", body["answer"].dump()) << "\n";
  }
  std::cerr << "family " << body.value("family", "") << ", module " << body.value("module", "")
            << ", " << body["timings_ms"].value("total", 0.0) << " ms\n";
  return 0;
}

// A VSI-Bench question file: {"questions": [...]}, a JSON array, or JSON lines.
std::vector<json> read_questions(const std::string& path) {
  std::ifstream in(path);
  if (!in) usage_error("cannot open '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  std::vector<json> questions;
  const json whole = json::parse(content, nullptr, false);
  if (!whole.is_discarded()) {
    const json& list = whole.is_object() && whole.contains("questions") ? whole["questions"] : whole;
    if (!list.is_array()) usage_error("'" + path + "' holds no list of questions");
    for (const auto& q : list) questions.push_back(q);
    return questions;
  }
  std::istringstream lines(content);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const json q = json::parse(line, nullptr, false);
    if (q.is_discarded()) usage_error(path + ":" + std::to_string(n) + ": not JSON");
    questions.push_back(q);
  }
  return questions;
}

// The object phrases of a parsed question (the answer's evidence.question)
// that resolved to no class of the scene, qualifier objects included: the
// gaps between the question's wording and the scene's labels.
void collect_unresolved(const json& node, std::map<std::string, int>& unresolved) {
  if (node.is_object()) {
    if (node.contains("resolved") && node["resolved"] == false && !node.contains("room_id") &&
        node.value("head", "") != "") {
      ++unresolved[node.value("head", "")];
    }
    for (const auto& [key, value] : node.items()) collect_unresolved(value, unresolved);
  } else if (node.is_array()) {
    for (const auto& item : node) collect_unresolved(item, unresolved);
  }
}

void progress(size_t done, size_t total, int failed) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu  errors %d", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total, failed);
  if (done == total) std::fputc('\n', stderr);
}

int eval(const Options& o) {
  if (o.positional.empty()) usage_error("eval needs at least one questions file");
  std::vector<json> questions;
  for (const auto& path : o.positional) {
    for (auto& q : read_questions(path)) questions.push_back(std::move(q));
  }
  if (o.limit > 0 && questions.size() > static_cast<size_t>(o.limit)) questions.resize(o.limit);
  ServerClient client(o);
  graft::metrics::Scoreboard board;
  json rows = json::array();
  int errors = 0, needs_model = 0;
  std::map<std::string, int> unresolved;  // phrase -> questions naming it
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < questions.size(); ++i) {
    const json& q = questions[i];
    const std::string type = q.value("question_type", "");
    const std::string truth = q.contains("ground_truth") ? (q["ground_truth"].is_string() ? q["ground_truth"].get<std::string>() : q["ground_truth"].dump()) : "";
    const auto [status, body] = client.post(
        "/v1/answer", answer_request(o, q.value("scene_name", ""), q.value("question", ""),
                                     q.value("options", json::array()), true));
    if (status == 0) {
      std::fprintf(stderr, "\ngraft: %s\n", error_message(body).c_str());
      return 1;
    }
    std::string prediction;
    json row = {{"scene_name", q.value("scene_name", "")}, {"question_type", type},
                {"question", q.value("question", "")}, {"ground_truth", truth}, {"status", status}};
    if (status == 200 && !body["answer"].is_null()) {
      prediction = body["answer"].is_string() ? body["answer"].get<std::string>() : body["answer"].dump();
      row["module"] = body.value("module", "");
    } else if (status == 200) {
      ++needs_model;
      row["needs_model"] = true;
      row["needs_model_reason"] = body.value("needs_model_reason", "");
    } else {
      ++errors;
      row["error"] = error_message(body);
    }
    if (status == 200 && body.contains("evidence")) collect_unresolved(body["evidence"].value("question", json()), unresolved);
    row["prediction"] = prediction;
    row["score"] = type.empty() ? 0.0 : board.add_answer(type, prediction, truth);
    rows.push_back(row);
    progress(i + 1, questions.size(), errors);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << board.table();
  std::cout << questions.size() << " questions in " << seconds << " s; " << needs_model
            << " needed a model (scored 0), " << errors << " errors\n";
  std::cout << "unresolved phrases (" << unresolved.size() << "):";
  for (const auto& [phrase, n] : unresolved) std::cout << " '" << phrase << "' x" << n;
  std::cout << "\n";
  json report = board.to_json();
  report["backbone"] = o.backbone;
  report["routing"] = o.routing;
  report["method"] = o.method;
  report["needs_model"] = needs_model;
  report["errors"] = errors;
  report["unresolved_phrases"] = unresolved;
  report["seconds"] = seconds;
  report["answers"] = rows;
  if (!o.report.empty()) {
    std::ofstream(o.report) << report.dump(2) << "\n";
    std::cerr << "report written to " << o.report << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_args(argc, argv);
  try {
    return o.command == "ask" ? ask(o) : eval(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graft: %s\n", e.what());
    return 1;
  }
}
