// Question parsing (core/query) over the real VSI-Bench questions (shared
// data), and the worst case of rejecting a long text that is no question.
// Exits cleanly with a message when the data is absent.
//   bench_query --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "query/query.h"
#include "wire/wire.h"

namespace {

namespace fs = std::filesystem;
using namespace graft;

const fs::path kVsiDir = fs::path(GRAFT_SHARED_DIR) / "data" / "vsibench";

struct Question {
  std::string text, family;
  std::vector<std::string> options;
  const scene::Scene* scene = nullptr;
};

struct Workload {
  std::map<std::string, scene::Scene> scenes;
  std::vector<Question> questions;
};

const Workload& workload() {
  static const Workload loaded = [] {
    Workload w;
    const auto vocabulary =
        std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
    for (const auto& entry : fs::directory_iterator(kVsiDir / "meta")) {
      for (auto& parsed : scene::load_scene_file(entry.path())) {
        parsed = graft::scene::with_vocabulary(parsed, vocabulary);
        w.scenes.emplace(parsed.id(), std::move(parsed));
      }
    }
    for (const auto& entry : fs::directory_iterator(kVsiDir / "questions")) {
      std::ifstream in(entry.path());
      const auto document = nlohmann::json::parse(in);
      for (const auto& q : document.at("questions")) {
        Question question{q.at("question"), q.at("question_type"), {}, &w.scenes.at(q.at("scene_name"))};
        if (q.contains("options")) question.options = q["options"].get<std::vector<std::string>>();
        w.questions.push_back(std::move(question));
      }
    }
    return w;
  }();
  return loaded;
}

void parse_family(benchmark::State& state, const std::string& family) {
  std::vector<const Question*> chosen;
  for (const auto& q : workload().questions) {
    if (family.empty() || q.family == family) chosen.push_back(&q);
  }
  size_t i = 0;
  for (auto _ : state) {
    const Question& q = *chosen[i];
    benchmark::DoNotOptimize(query::parse_question(q.text, q.options, *q.scene));
    if (++i == chosen.size()) i = 0;
  }
  state.counters["questions"] = static_cast<double>(chosen.size());
}

void BM_ParseOneRealQuestion(benchmark::State& state) { parse_family(state, ""); }
BENCHMARK(BM_ParseOneRealQuestion);

void BM_ParseRoutePlanning(benchmark::State& state) { parse_family(state, "route_planning"); }
BENCHMARK(BM_ParseRoutePlanning);

void BM_ParseAppearanceOrder(benchmark::State& state) { parse_family(state, "obj_appearance_order"); }
BENCHMARK(BM_ParseAppearanceOrder);

// The whole shared question set, parse plus the JSON the API shows.
void BM_ParseAllRealQuestionsToJson(benchmark::State& state) {
  for (auto _ : state) {
    for (const auto& q : workload().questions) {
      benchmark::DoNotOptimize(wire::to_json(query::parse_question(q.text, q.options, *q.scene)));
    }
  }
  state.counters["questions"] = static_cast<double>(workload().questions.size());
}
BENCHMARK(BM_ParseAllRealQuestionsToJson)->Unit(benchmark::kMillisecond);

// Just under the length cap, made of question words so every pattern gets far
// before failing: the slowest way to earn a 422.
void BM_RejectLongWordSalad(benchmark::State& state) {
  const std::vector<std::string> words = {"which", "standing", "by", "the", "facing", ",", "is", "to", "my",
                                          "closest", "how", "many", "are", "where", "of", "and", "sofa"};
  std::mt19937 random(1);
  std::string text;
  while (text.size() < 3950) text += words[random() % words.size()] + " ";
  const scene::Scene& scene = workload().scenes.begin()->second;
  for (auto _ : state) {
    try {
      benchmark::DoNotOptimize(query::parse_question(text, {}, scene));
    } catch (const Error& error) {
      benchmark::DoNotOptimize(error.kind());
    }
  }
}
BENCHMARK(BM_RejectLongWordSalad)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  if (!fs::is_directory(kVsiDir / "questions") || !fs::is_directory(kVsiDir / "meta")) {
    std::cout << "bench_query: VSI-Bench data not found under " << kVsiDir << "; nothing to measure\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
