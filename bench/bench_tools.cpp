// The five tools over the real VSI-Bench scenes (shared data), in process, and
// loading all 288 scenes; and the distance tool between two synthetic classes
// of 5,000 instances each. Without the shared data only the synthetic one runs.
//   bench_tools --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>
#include <random>

#include "scene/scene.h"
#include "tools/tools.h"
#include "wire/wire.h"

namespace {

namespace fs = std::filesystem;
using graft::scene::Scene;
using graft::scene::SceneBuilder;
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
      for (const auto& [key, positions] : scene->class_index()) {
        if (positions.size() == 1) out.push_back({scene.get(), scene->objects()[positions[0]].label, "", {}});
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


void BM_BoxDistance(benchmark::State& state) {
  // Consecutive objects of every scene: near and far, rotated boxes.
  std::vector<std::pair<const graft::geometry::OrientedBox*, const graft::geometry::OrientedBox*>> pairs;
  for (const auto& [id, scene] : store().scenes()) {
    for (size_t i = 0; i + 1 < scene->objects().size(); ++i) {
      pairs.push_back({&scene->objects()[i].box, &scene->objects()[i + 1].box});
    }
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(graft::geometry::box_distance(*pairs[i].first, *pairs[i].second));
    if (++i == pairs.size()) i = 0;
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
}

void BM_DistanceTool(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::distance(*c.scene, c.a, c.b); });
}

void BM_ProximityTool4Candidates(benchmark::State& state) {
  over(state, class_pairs(),
       [](const Call& c) { return graft::tools::proximity(*c.scene, c.a, c.candidates); });
}

void BM_CountToolAllClasses(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::count(*c.scene, std::nullopt); });
}

void BM_CountToolOneClass(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::count(*c.scene, c.a); });
}

void BM_SizeTool(benchmark::State& state) {
  over(state, single_instances(), [](const Call& c) { return graft::tools::size(*c.scene, c.a); });
}

void BM_RoomTool(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) { return graft::tools::room(*c.scene, std::nullopt); });
}

// The path the server takes: JSON arguments validated, the tool run, JSON built.
void BM_RunToolDistanceJson(benchmark::State& state) {
  over(state, class_pairs(), [](const Call& c) {
    return graft::wire::run_tool(*c.scene, "distance", {{"class_a", c.a}, {"class_b", c.b}});
  });
}

// Two classes of `per_class` boxes of furniture sizes (0.3 to 2 m), yawed and
// slightly tilted at random, scattered over a floor that grows with the count
// (about 4 m^2 per box, as in a big warehouse): the worst realistic case for
// the class-to-class distance. Fixed seed, so every run measures the same scene.
Scene two_big_classes(int per_class) {
  std::mt19937 rng(20261218);
  const double side = 2.0 * std::sqrt(2.0 * per_class);
  std::uniform_real_distribution<double> place(0.0, side), size(0.3, 2.0), height(0.0, 2.5),
      yaw(-M_PI, M_PI), tilt(-0.1, 0.1);
  SceneBuilder scene;
  scene.id() = "warehouse";
  for (const char* label : {"chair", "table"}) {
    for (int i = 0; i < per_class; ++i) {
      graft::scene::ObjectNode object;
      object.label = label;
      object.id = std::string(label) + "_" + std::to_string(i + 1);
      object.box.center = {place(rng), place(rng), height(rng)};
      object.box.extents = {size(rng), size(rng), size(rng)};
      object.box.world_from_box = Eigen::AngleAxisd(yaw(rng), graft::geometry::Vec3::UnitZ()) *
                                  Eigen::AngleAxisd(tilt(rng), graft::geometry::Vec3::UnitX());
      scene.objects().push_back(std::move(object));
    }
  }
  return scene.build();
}

void BM_DistanceTool_Synthetic5000x5000(benchmark::State& state) {
  const Scene scene = two_big_classes(5000);
  for (auto _ : state) benchmark::DoNotOptimize(graft::tools::distance(scene, "chair", "table"));
  const auto result = graft::tools::distance(scene, "chair", "table");
  state.counters["distance_mm"] = 1000 * result.distance;
  state.counters["instances"] = static_cast<double>(scene.objects().size());
}
BENCHMARK(BM_DistanceTool_Synthetic5000x5000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (fs::is_directory(kMetaDir)) {
    benchmark::RegisterBenchmark("BM_LoadAll288Scenes", BM_LoadAll288Scenes)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_BoxDistance", BM_BoxDistance);
    benchmark::RegisterBenchmark("BM_DistanceTool", BM_DistanceTool);
    benchmark::RegisterBenchmark("BM_ProximityTool4Candidates", BM_ProximityTool4Candidates);
    benchmark::RegisterBenchmark("BM_CountToolAllClasses", BM_CountToolAllClasses);
    benchmark::RegisterBenchmark("BM_CountToolOneClass", BM_CountToolOneClass);
    benchmark::RegisterBenchmark("BM_SizeTool", BM_SizeTool);
    benchmark::RegisterBenchmark("BM_RoomTool", BM_RoomTool);
    benchmark::RegisterBenchmark("BM_RunToolDistanceJson", BM_RunToolDistanceJson);
  } else {
    std::cout << "bench_tools: VSI-Bench meta not found at " << kMetaDir
              << "; only the synthetic benchmarks run\n";
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
