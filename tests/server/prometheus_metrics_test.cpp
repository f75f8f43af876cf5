// GET /metrics of the real graft-server binary, after real traffic (tool
// routes, unknown paths, refusals, and model calls against the real mock model
// that succeed, fail, time out, queue and are turned away): the text is checked
// line by line against the Prometheus text exposition format 0.0.4 (HELP and
// TYPE before a family's samples, name and label syntax, escaping, cumulative
// histogram buckets ending in +Inf with _sum and _count, counters that never go
// down between scrapes), the numbers against the traffic, and the whole scrape
// by promtool (Debian's prometheus package) where it is installed.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <thread>

#include "fixtures.h"
#include "http_helpers.h"
#include "metrics.h"
#include "mock_process.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";
const json kCountQuestion = {{"scene_id", "apartment"},
                             {"backbone", "mllm"},
                             {"question", "How many chair(s) are in this room?"}};
constexpr int kHangGuardS = 30;

bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// One parsed exposition: every sample by "name{labels}" (labels sorted as
// written), with the family it belongs to and the family's type.
struct Exposition {
  std::map<std::string, double> samples;
  std::map<std::string, std::string> types;  // family -> type
  std::vector<std::string> problems;

  double value(const std::string& series) const {
    const auto it = samples.find(series);
    return it == samples.end() ? std::nan("") : it->second;
  }
};

const std::regex kMetricName("[a-zA-Z_:][a-zA-Z0-9_:]*");
const std::regex kLabelName("[a-zA-Z_][a-zA-Z0-9_]*");

// Parses `name="value",...` (escapes \\ \" \n only) into pairs; false on bad syntax.
bool parse_labels(const std::string& text, std::vector<std::pair<std::string, std::string>>& labels) {
  size_t i = 0;
  while (i < text.size()) {
    const size_t eq = text.find('=', i);
    if (eq == std::string::npos || !std::regex_match(text.substr(i, eq - i), kLabelName)) return false;
    if (eq + 1 >= text.size() || text[eq + 1] != '"') return false;
    std::string value;
    size_t j = eq + 2;
    for (; j < text.size() && text[j] != '"'; ++j) {
      if (text[j] == '\\') {
        if (++j >= text.size()) return false;
        if (text[j] == 'n') value += '\n';
        else if (text[j] == '\\' || text[j] == '"') value += text[j];
        else return false;
      } else if (text[j] == '\n') {
        return false;
      } else {
        value += text[j];
      }
    }
    if (j >= text.size()) return false;
    labels.emplace_back(text.substr(i, eq - i), value);
    i = j + 1;
    if (i < text.size()) {
      if (text[i] != ',') return false;
      ++i;
    }
  }
  return true;
}

bool parse_value(const std::string& text, double& value) {
  if (text == "+Inf") value = INFINITY;
  else if (text == "-Inf") value = -INFINITY;
  else if (text == "NaN") value = NAN;
  else {
    char* end = nullptr;
    value = std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size();
  }
  return true;
}

// The family a sample name belongs to, given the family being read.
bool belongs(const std::string& sample, const std::string& family, const std::string& type) {
  if (sample == family) return type != "histogram";
  if (type != "histogram") return false;
  return sample == family + "_bucket" || sample == family + "_sum" || sample == family + "_count";
}

Exposition parse_exposition(const std::string& text) {
  Exposition out;
  auto problem = [&](const std::string& line, const std::string& what) { out.problems.push_back(what + ": " + line); };
  if (text.empty() || text.back() != '\n') out.problems.push_back("the text does not end in a newline");
  std::set<std::string> helped, finished;
  std::string family, type;
  // Histogram series (labels without le) -> buckets in order, for the checks below.
  std::map<std::string, std::vector<std::pair<double, double>>> buckets;
  std::map<std::string, double> counts;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) {
      const std::string rest = line.substr(7);
      const std::string name = rest.substr(0, rest.find(' '));
      if (!std::regex_match(name, kMetricName)) problem(line, "bad metric name");
      if (line[2] == 'H') {
        if (!helped.insert(name).second) problem(line, "a second HELP");
        if (name != family) {
          if (!family.empty()) finished.insert(family);
          if (finished.count(name)) problem(line, "a family split in two");
          family = name;
          type.clear();
        }
      } else {
        if (name != family || !type.empty()) problem(line, "TYPE not right after its HELP");
        type = rest.substr(rest.find(' ') + 1);
        if (type != "counter" && type != "gauge" && type != "histogram") problem(line, "unexpected type");
        out.types[name] = type;
      }
      continue;
    }
    if (line.empty() || line[0] == '#') {
      problem(line, "an empty line or unknown comment");
      continue;
    }
    const size_t brace = line.find('{');
    const size_t space = line.rfind(' ');
    if (space == std::string::npos) {
      problem(line, "no value");
      continue;
    }
    const std::string name = line.substr(0, std::min(brace, space));
    std::string label_text;
    if (brace != std::string::npos && brace < space) {
      const size_t close = line.rfind('}', space);
      if (close == std::string::npos || close + 1 != space) {
        problem(line, "labels not closed before the value");
        continue;
      }
      label_text = line.substr(brace + 1, close - brace - 1);
    }
    std::vector<std::pair<std::string, std::string>> labels;
    double value = 0;
    if (!std::regex_match(name, kMetricName)) problem(line, "bad sample name");
    if (!parse_labels(label_text, labels)) problem(line, "bad labels");
    if (!parse_value(line.substr(space + 1), value)) problem(line, "bad value");
    if (type.empty() || !belongs(name, family, type)) problem(line, "a sample outside its family (or before HELP/TYPE)");
    if (type == "counter" && (name.size() < 6 || name.compare(name.size() - 6, 6, "_total") != 0))
      problem(line, "a counter not named *_total");
    if ((type == "counter" || name.find("_bucket") != std::string::npos) && !(value >= 0))
      problem(line, "a negative count");
    if (out.samples.count(name + "{" + label_text + "}")) problem(line, "a repeated series");
    out.samples[name + "{" + label_text + "}"] = value;

    if (type == "histogram") {
      std::string series;
      double le = NAN;
      for (const auto& [key, text_value] : labels) {
        if (key == "le") {
          if (!parse_value(text_value, le)) problem(line, "bad le");
        } else {
          series += key + "=" + text_value + ",";
        }
      }
      series = family + "{" + series + "}";
      if (name == family + "_bucket") {
        if (std::isnan(le)) problem(line, "a bucket without le");
        buckets[series].emplace_back(le, value);
      } else if (name == family + "_count") {
        counts[series] = value;
      }
    }
  }
  for (const auto& [series, list] : buckets) {
    for (size_t i = 1; i < list.size(); ++i) {
      if (!(list[i].first > list[i - 1].first)) out.problems.push_back(series + ": le not ascending");
      if (list[i].second < list[i - 1].second) out.problems.push_back(series + ": buckets not cumulative");
    }
    if (list.empty() || !std::isinf(list.back().first)) out.problems.push_back(series + ": no le=\"+Inf\" bucket last");
    if (!counts.count(series) || counts[series] != list.back().second)
      out.problems.push_back(series + ": _count is not the +Inf bucket");
  }
  return out;
}

class MetricsScrape : public ::testing::Test {
 protected:
  void SetUp() override { start(json::object()); }

  // (Re)starts the server; `model` overrides the model settings below.
  void start(const json& model) {
    server_.reset();
    dir_ = make_temp_dir("metrics");
    write_scene_folder(dir_ / "scenes");
    json settings = {{"base_url", mock_.base_url()},
                     {"api_key_env", "GRAFT_TEST_UNSET_KEY"},
                     {"retries", 0},
                     {"timeout_s", 2},
                     {"attempt_timeout_s", 2},
                     {"max_concurrent", 1},
                     {"max_queue", 1}};
    settings.update(model);
    write_config(dir_ / "graft.json", {{"model", settings}});
    server_ = std::make_unique<ServerProcess>(
        std::vector<std::string>{GRAFT_SERVER_BINARY, "--config", (dir_ / "graft.json").string(), "--scenes",
                                 kSampleScene, (dir_ / "scenes").string(), "--port", "0"},
        dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }

  httplib::Result scrape() {
    httplib::Client client("127.0.0.1", server_->port());
    return client.Get("/metrics");
  }

  Exposition scrape_checked() {
    const auto result = scrape();
    EXPECT_TRUE(result);
    if (!result) return {};
    EXPECT_EQ(result->status, 200);
    EXPECT_EQ(result->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
    Exposition parsed = parse_exposition(result->body);
    for (const std::string& p : parsed.problems) ADD_FAILURE() << p;
    last_text_ = result->body;
    return parsed;
  }

  int answer() {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(kHangGuardS, 0);
    const auto result = client.Post("/v1/answer", kCountQuestion.dump(), "application/json");
    return result ? result->status : 0;
  }

  mock_model::MockProcess mock_;
  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
  std::string last_text_;
};

TEST_F(MetricsScrape, CountsTheTrafficInTheExpositionFormat) {
  httplib::Client client("127.0.0.1", server_->port());
  for (int i = 0; i < 3; ++i) ASSERT_EQ(client.Get("/v1/scenes/apartment")->status, 200);
  ASSERT_EQ(client.Get("/v1/scenes/nowhere")->status, 404);
  ASSERT_EQ(client.Get("/v2/unknown/path/1")->status, 404);
  ASSERT_EQ(client.Get("/v2/unknown/path/2")->status, 404);
  ASSERT_EQ(client.Post("/v1/scenes/apartment/tools/count", "x", "text/plain")->status, 415);
  ASSERT_EQ(client.Delete("/v1/scenes")->status, 405);

  mock_.script({{{"text", "3"}}, {{"fault", "status"}, {"status", 500}}, {{"fault", "hold"}, {"text", "3"}}});
  EXPECT_EQ(answer(), 200);
  EXPECT_EQ(answer(), 502);
  EXPECT_EQ(answer(), 504);

  const Exposition first = scrape_checked();
  EXPECT_EQ(first.value(R"(graft_http_requests_total{route="/v1/scenes/{scene_id}",status="200"})"), 3);
  EXPECT_EQ(first.value(R"(graft_http_requests_total{route="/v1/scenes/{scene_id}",status="404"})"), 1);
  EXPECT_EQ(first.value(R"(graft_http_requests_total{route="unmatched",status="404"})"), 2);
  EXPECT_EQ(first.value(R"(graft_http_requests_total{route="/v1/scenes",status="405"})"), 1);
  EXPECT_EQ(first.value(R"(graft_http_requests_total{route="/v1/answer",status="504"})"), 1);
  EXPECT_EQ(first.value(R"(graft_http_request_duration_seconds_count{route="/v1/scenes/{scene_id}"})"), 4);
  // Only route patterns become labels: no raw path or scene id.
  EXPECT_EQ(last_text_.find("/v2/unknown"), std::string::npos);
  EXPECT_EQ(last_text_.find("apartment"), std::string::npos);

  EXPECT_EQ(first.value(R"(graft_model_calls_total{outcome="ok"})"), 1);
  EXPECT_EQ(first.value(R"(graft_model_calls_total{outcome="upstream_error"})"), 1);
  EXPECT_EQ(first.value(R"(graft_model_calls_total{outcome="timeout"})"), 1);
  EXPECT_EQ(first.value(R"(graft_model_calls_total{outcome="rate_limited"})"), 0);
  EXPECT_EQ(first.value(R"(graft_model_call_duration_seconds_count{outcome="ok"})"), 1);
  EXPECT_EQ(first.value(R"(graft_model_call_duration_seconds_count{outcome="upstream_error"})"), 1);
  EXPECT_EQ(first.value(R"(graft_model_call_duration_seconds_count{outcome="timeout"})"), 1);
  EXPECT_EQ(first.value("graft_model_calls_in_flight{}"), 0);
  EXPECT_EQ(first.value("graft_model_calls_queued{}"), 0);
  EXPECT_EQ(first.types.at("graft_http_request_duration_seconds"), "histogram");

  httplib::Client probe("127.0.0.1", server_->port());
  const Reply ready = get(probe, "/ready");
  EXPECT_EQ(first.value("graft_scenes_loaded{}"), ready.body["scenes"].get<double>());
  EXPECT_EQ(first.value("graft_scenes_failed{}"), ready.body["failed"].get<double>());
  EXPECT_GT(first.value("graft_scenes_failed{}"), 0);
  EXPECT_EQ(first.value(R"(graft_build_info{version="0.1.0"})"), 1);

  // Counters and histogram counts never go down between scrapes.
  ASSERT_EQ(client.Get("/v1/scenes/apartment")->status, 200);
  const Exposition second = scrape_checked();
  for (const auto& [series, value] : first.samples) {
    const std::string family = series.substr(0, series.find('{'));
    const bool monotone = family.size() > 6 && (family.compare(family.size() - 6, 6, "_total") == 0 ||
                                                family.find("_bucket") != std::string::npos ||
                                                family.find("_count") != std::string::npos);
    if (monotone) {
      EXPECT_GE(second.value(series), value) << series;
    }
  }
  EXPECT_EQ(second.value(R"(graft_http_requests_total{route="/v1/scenes/{scene_id}",status="200"})"), 4);
  EXPECT_EQ(second.value(R"(graft_http_requests_total{route="/metrics",status="200"})"), 1);
}

// The model holds its replies until released (and the timeout is far off),
// so the gauges are read while one call is in flight and one queued.
TEST_F(MetricsScrape, GaugesShowCallsInFlightAndQueuedAndTheRefusal) {
  start({{"timeout_s", 600}, {"attempt_timeout_s", 600}});
  if (HasFatalFailure()) return;
  mock_.set_default({{"fault", "hold"}, {"text", "3"}});
  std::atomic<int> answered{0};
  std::vector<std::thread> calls;
  for (int i = 0; i < 2; ++i) calls.emplace_back([&] { answered += answer() == 200; });
  // Wait (bounded) until both calls are at the gate: one in flight, one queued.
  Exposition busy;
  for (int tries = 0; tries < 2000; ++tries) {
    const auto result = scrape();
    if (result) busy = parse_exposition(result->body);
    if (busy.value("graft_model_calls_queued{}") == 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(busy.value("graft_model_calls_in_flight{}"), 1);
  EXPECT_EQ(busy.value("graft_model_calls_queued{}"), 1);
  httplib::Client client("127.0.0.1", server_->port());
  const auto refused = client.Post("/v1/answer", {{"X-Request-Id", "turned-away"}}, kCountQuestion.dump(),
                                   "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 429);
  EXPECT_EQ(refused->get_header_value("X-Request-Id"), "turned-away");
  EXPECT_EQ(answered.load(), 0) << "a held call was answered";
  mock_.release(2);
  for (auto& t : calls) t.join();
  EXPECT_EQ(answered.load(), 2);
  const Exposition after = scrape_checked();
  EXPECT_EQ(after.value(R"(graft_model_calls_total{outcome="rate_limited"})"), 1);
  EXPECT_EQ(after.value("graft_model_calls_in_flight{}"), 0);
  EXPECT_EQ(after.value("graft_model_calls_queued{}"), 0);
}

TEST_F(MetricsScrape, PromtoolAcceptsTheScrape) {
  httplib::Client client("127.0.0.1", server_->port());
  ASSERT_EQ(client.Get("/v1/scenes/apartment")->status, 200);
  mock_.set_default({{"text", "3"}});
  ASSERT_EQ(answer(), 200);
  const auto result = scrape();
  ASSERT_TRUE(result);
  if (std::system("command -v promtool > /dev/null 2>&1") != 0) {
    if (running_in_ci()) FAIL() << "CI=true but promtool is missing (Debian package prometheus)";
    GTEST_SKIP() << "promtool is missing (Debian package prometheus; scripts/install-deps.sh installs it)";
  }
  const fs::path file = dir_ / "scrape.txt";
  std::ofstream(file) << result->body;
  const std::string command = "promtool check metrics < " + file.string() + " > " + (dir_ / "promtool.txt").string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream report(dir_ / "promtool.txt");
  const std::string said((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_EQ(status, 0) << said << "\n" << result->body;
  EXPECT_EQ(said, "") << result->body;
}

TEST(MetricsText, LabelValuesAreEscaped) {
  EXPECT_EQ(server::escape_label_value("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
  EXPECT_EQ(server::escape_label_value("/v1/scenes/{scene_id}"), "/v1/scenes/{scene_id}");
}

}  // namespace
}  // namespace graft::testing
