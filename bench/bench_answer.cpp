// Orchestration overhead, in process: the rules backbone over every shared
// VSI-Bench question, and the MLLM path with a backbone that answers at once
// (so the time is ours: parse + evidence + prompt + reply reading).
//   bench_answer --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "answer/answer.h"
#include "ego/ego.h"
#include "wire/wire.h"

namespace {

namespace fs = std::filesystem;
using graft::answer::AnswerRequest;
using graft::answer::Orchestrator;

const fs::path kData = fs::path(GRAFT_SHARED_DIR) / "data" / "vsibench";

struct Question {
  std::string scene;
  AnswerRequest request;
};

const graft::scene::SceneStore& vsibench() {
  static const auto store = graft::scene::SceneStore::load({kData / "meta"}, {});
  return *store;
}

const std::vector<Question>& questions() {
  static const std::vector<Question> all = [] {
    std::vector<Question> out;
    for (const auto& entry : fs::directory_iterator(kData / "questions")) {
      std::ifstream in(entry.path());
      const auto file = nlohmann::json::parse(in);  // kept alive: the loop borrows from it
      for (const auto& q : file["questions"]) {
        Question item{q["scene_name"], {}};
        item.request.question = q["question"];
        if (q.contains("options")) item.request.options = q["options"].get<std::vector<std::string>>();
        out.push_back(item);
      }
    }
    return out;
  }();
  return all;
}

// A model that answers instantly, so the measured time is the orchestrator's.
class InstantBackbone : public graft::answer::Backbone {
 public:
  graft::answer::ModelReply complete(const graft::answer::ModelRequest&) const override {
    graft::answer::ModelReply reply;
    reply.text = "A";
    return reply;
  }
  std::string name() const override { return "instant"; }
};

void BM_RulesBackboneWholeQuestionSet(benchmark::State& state) {
  const Orchestrator orchestrator({}, nullptr, nullptr);
  size_t answered = 0;
  for (auto _ : state) {
    for (const auto& q : questions()) {
      try {
        answered += !orchestrator.answer(*vsibench().get(q.scene), q.request).needs_model;
      } catch (const graft::Error&) {
        // Appearance order on frameless scenes: a 400, part of the work measured.
      }
    }
  }
  state.counters["questions"] = static_cast<double>(questions().size());
  state.counters["answered_per_run"] = static_cast<double>(answered) / state.iterations();
}
BENCHMARK(BM_RulesBackboneWholeQuestionSet)->Unit(benchmark::kMillisecond);

// The sample apartment with frames: BEV render, frame ranking and image reads
// are all inside the measured path.
const graft::scene::Scene& apartment() {
  static const auto store = [] {
    graft::scene::StoreOptions options;
    options.complete_scene = [](const graft::scene::Scene& s) { return graft::ego::compute_visible_frames(s, {}); };
    return graft::scene::SceneStore::load({fs::path(GRAFT_SAMPLE_DIR) / "apartment" / "scene.json"}, options);
  }();
  return *store->get("apartment");
}

void BM_MllmOverhead(benchmark::State& state, const char* question, std::vector<std::string> options) {
  const Orchestrator orchestrator({}, std::make_shared<InstantBackbone>(), graft::wire::model_formats());
  AnswerRequest request;
  request.question = question;
  request.options = std::move(options);
  request.backbone = "mllm";
  for (auto _ : state) {
    const auto result = orchestrator.answer(apartment(), request);
    benchmark::DoNotOptimize(result.answer);
    state.counters["overhead_ms"] = result.timings.total_ms - result.timings.model_ms;
  }
}
BENCHMARK_CAPTURE(BM_MllmOverhead, tools_count, "How many chair(s) are in this room?",
                  std::vector<std::string>{})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MllmOverhead, bev_direction,
                  "If I am standing by the sofa and facing the tv, is the stove to my front-left, "
                  "front-right, back-left, or back-right?",
                  std::vector<std::string>{"A. back-right", "B. front-right", "C. front-left", "D. back-left"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MllmOverhead, ego_visual, "What color is the sofa?", std::vector<std::string>{})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  if (!fs::is_directory(kData / "questions")) {
    std::cerr << "bench_answer: VSI-Bench data not found under " << kData << "; nothing to measure\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
