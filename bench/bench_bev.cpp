// BEV render + PNG encode: a 640x480 view of 30 objects (target < 3 ms on one core).
#include <benchmark/benchmark.h>

#include <cmath>

#include "bev/bev.h"

namespace {

using namespace graft;

// 30 boxes of furniture sizes, scattered over a 8 m x 6 m room, at assorted yaws.
scene::Scene thirty_objects() {
  scene::SceneBuilder s;
  s.id() = "bench";
  for (int i = 0; i < 30; ++i) {
    scene::ObjectNode o;
    o.id = "object_" + std::to_string(i);
    o.label = i < 10 ? "chair" : "thing " + std::to_string(i);
    o.box.center = geometry::Vec3(std::fmod(i * 2.7, 8.0), std::fmod(i * 1.9, 6.0), 0.4);
    o.box.extents = geometry::Vec3(0.4 + std::fmod(i * 0.37, 1.6), 0.3 + std::fmod(i * 0.23, 0.9), 0.8);
    o.box.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(i * 0.41, geometry::Vec3::UnitZ()));
    o.normal = geometry::Vec3(std::cos(i * 0.41), std::sin(i * 0.41), 0);
    s.objects().push_back(o);
  }
  s.vocabulary() = std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  return s.build();
}

void BM_RelativeDirection_30Objects_640x480(benchmark::State& state) {
  const scene::Scene scene = thirty_objects();
  bev::RelativeDirectionRequest request;
  request.standing = "object_12";
  request.facing = "object_20";
  request.target = "object_27";
  request.classes = {bev::kEveryClass};  // all 30, not the three roles alone
  size_t bytes = 0;
  for (auto _ : state) {
    const bev::RelativeDirectionResult r = bev::render_relative_direction(scene, request, {});
    bytes = r.image.png.size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RelativeDirection_30Objects_640x480)->Unit(benchmark::kMillisecond);

void BM_Route_30Objects_640x480(benchmark::State& state) {
  const scene::Scene scene = thirty_objects();
  bev::RouteRequest request;
  request.start = "object_12";
  request.facing = "object_20";
  request.waypoints = {"chair", "object_15", "column", "chair"};  // 10 chairs each, one absent
  request.target = "object_27";
  for (auto _ : state) {
    const bev::RouteResult r = bev::render_route(scene, request, {});
    benchmark::DoNotOptimize(r.image.png.size());
  }
}
BENCHMARK(BM_Route_30Objects_640x480)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
