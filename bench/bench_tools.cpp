// The five tools over the real VSI-Bench scenes (shared data), in process, and
// loading all 288 scenes. Exits cleanly with a message when the data is absent.
//   bench_tools --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>

#include "scene/scene.h"
#include "tools/tools.h"

namespace {

namespace fs = std::filesystem;
using graft::scene::Scene;
using graft::scene::SceneStore;

const fs::path kMetaDir = fs::path(GRAFT_SHARED_DIR) / "data" / "vsibench" / "meta";

const SceneStore& store() {
  static const auto loaded = SceneStore::load({kMetaDir}, {});
  return *loaded;
}

// One tool call of the workload: a scene and the names it is asked about.
struct Call {
  const Scene* scene;
  std::string a, b;
  std::vector<std::string> candidates;
};

// Every pair of distinct classes of every scene: the distance workload, and
// (with the next three classes as candidates) the proximity workload.
const std::vector<Call>& class_pairs() {
  static const std::vector<Call> calls = [] {
    std::vector<Call> out;
    for (const auto& [id, scene] : store().scenes()) {
      std::vector<std::string> labels;
      for (const auto& [label, count] : scene->class_counts()) labels.push_back(label);
      for (size_t i = 0; i < labels.size(); ++i) {
        for (size_t j = i + 1; j < labels.size(); ++j) {
          std::vector<std::string> candidates;  // up to four classes other than the anchor
          for (size_t k = j; k < labels.size() && candidates.size() < 4; ++k) candidates.push_back(labels[k]);
          out.push_back({scene.get(), labels[i], labels[j], candidates});
        }
      }
    }
    return out;
  }();
  return calls;
}

// Every class with a single instance: the size workload.
const std::vector<Call>& single_instances() {
  static const std::vector<Call> calls = [] {
    std::vector<Call> out;
    for (const auto& [id, scene] : store().scenes()) {
      for (const auto& [key, positions] : scene->class_index) {
        if (positions.size() == 1) out.push_back({scene.get(), scene->objects[positions[0]].label, "", {}});
      }
    }
    return out;
  }();
  return calls;
}

// Cycles through a workload, one call per benchmark iteration.
template <typename F>
void over(benchmark::State& state, const std::vector<Call>& calls, F&& call) {
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(call(calls[i]));
    if (++i == calls.size()) i = 0;
  }
  state.counters["workload"] = static_cast<double>(calls.size());
}

void BM_LoadAll288Scenes(benchmark::State& state) {
  size_t scenes = 0;
  for (auto _ : state) {
    const auto loaded = SceneStore::load({kMetaDir}, {});
    scenes = loaded->scenes().size();
    benchmark::DoNotOptimize(scenes);
  }
  state.counters["scenes"] = static_cast<double>(scenes);
}
BENCHMARK(BM_LoadAll288Scenes)->Unit(benchmark::kMillisecond);

void BM_BoxDistance(benchmark::State& state) {
  // Consecutive objects of every scene: near and far, rotated boxes.
  std::vector<std::pair<const graft::geometry::OrientedBox*, const graft::geometry::OrientedBox*>> pairs;
  for (const auto& [id, scene] : store().scenes()) {
    for (size_t i = 0; i + 1 < scene->objects.size(); ++i) {
      pairs.push_back({&scene->objects[i].box, &scene->objects[i + 1].box});
    }
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(graft::geometry::box_distance(*pairs[i].first, *pairs[i].second));
    if (++i == pairs.size()) i = 0;
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
}
BENCHMARK(BM_BoxDistance);

void BM_DistanceTool(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::distance(*c.scene, c.a, c.b); });
}
BENCHMARK(BM_DistanceTool);

void BM_ProximityTool4Candidates(benchmark::State& state) {
  over(state, class_pairs(),
       [](const Call& c) { return graft::tools::proximity(*c.scene, c.a, c.candidates); });
}
BENCHMARK(BM_ProximityTool4Candidates);

void BM_CountToolAllClasses(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::count(*c.scene, std::nullopt); });
}
BENCHMARK(BM_CountToolAllClasses);

void BM_CountToolOneClass(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::count(*c.scene, c.a); });
}
BENCHMARK(BM_CountToolOneClass);

void BM_SizeTool(benchmark::State& state) {
  over(state, single_instances(), [](const Call& c) { return graft::tools::size(*c.scene, c.a); });
}
BENCHMARK(BM_SizeTool);

void BM_RoomTool(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::room(*c.scene, std::nullopt); });
}
BENCHMARK(BM_RoomTool);

// The path the server takes: JSON arguments validated, the tool run, JSON built.
void BM_RunToolDistanceJson(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) {
    return graft::tools::run_tool(*c.scene, "distance", {{"class_a", c.a}, {"class_b", c.b}});
  });
}
BENCHMARK(BM_RunToolDistanceJson);

}  // namespace

int main(int argc, char** argv) {
  if (!fs::is_directory(kMetaDir)) {
    std::cout << "bench_tools: VSI-Bench meta not found at " << kMetaDir << "; nothing to measure\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
