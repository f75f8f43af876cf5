// Egocentric frame retrieval (Algorithm A3): ranking 10,000 posed frames for
// 4 targets in process, on a dense synthetic walk (most object-frame pairs
// reach the 8-corner test) and on the bundled apartment walk. Also the score
// of one object in one frame, appearance order and the load-time V_i.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "ego/ego.h"

namespace {

using graft::geometry::Vec3;

// Four pieces of furniture in a 6 m x 5 m room and a camera circling at 1.45 m
// with a slow wobble of heading, so most frames see one or more targets and
// the gate's every branch runs.
graft::scene::ScenePtr circling_scene(int frames) {
  auto s = std::make_unique<graft::scene::SceneBuilder>();
  s->id() = "bench";
  const Vec3 centres[4] = {{1.0, 1.0, 0.4}, {4.5, 1.2, 0.45}, {4.0, 3.8, 0.9}, {1.5, 3.5, 0.75}};
  const Vec3 sizes[4] = {{2.1, 0.9, 0.85}, {0.6, 0.6, 0.9}, {0.7, 0.7, 1.8}, {1.4, 0.8, 0.75}};
  const char* labels[4] = {"sofa", "stove", "refrigerator", "table"};
  for (int i = 0; i < 4; ++i) {
    graft::scene::ObjectNode o;
    o.id = labels[i];
    o.label = labels[i];
    o.box.center = centres[i];
    o.box.extents = sizes[i];
    o.box.world_from_box = Eigen::AngleAxisd(0.3 * i, Vec3::UnitZ());
    s->objects().push_back(o);
  }
  for (int t = 0; t < frames; ++t) {
    const double a = 2 * M_PI * t / 500.0;
    const Vec3 eye(3.0 + 1.6 * std::cos(a), 2.5 + 1.3 * std::sin(a), 1.45);
    const double yaw = a + M_PI + 0.8 * std::sin(0.037 * t);  // roughly towards the middle
    const Vec3 z(std::cos(yaw) * std::cos(-0.3), std::sin(yaw) * std::cos(-0.3), std::sin(-0.3));
    const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
    graft::scene::Frame f;
    f.index = t;
    f.timestamp = 0.1 * t;
    f.camera.world_from_cam_rotation.col(0) = x;
    f.camera.world_from_cam_rotation.col(1) = z.cross(x);
    f.camera.world_from_cam_rotation.col(2) = z;
    f.camera.center = eye;
    f.camera.fx = f.camera.fy = 525;
    f.camera.cx = 320;
    f.camera.cy = 240;
    f.camera.width = 640;
    f.camera.height = 480;
    s->frames().push_back(f);
  }
  s->vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>();
  return s->build_shared();
}

void BM_Rank10000Frames4Targets(benchmark::State& state) {
  const auto scene = circling_scene(10000);
  const auto targets = graft::ego::resolve_targets(*scene, {"sofa", "stove", "refrigerator", "table"}, {});
  const graft::ego::Params params;
  size_t candidates = 0;
  for (auto _ : state) {
    const auto ranking = graft::ego::rank_frames(*scene, targets, params);
    candidates = ranking.candidate_frames;
    benchmark::DoNotOptimize(ranking.frames.data());
  }
  state.counters["candidate_frames"] = static_cast<double>(candidates);
  state.counters["projections"] = 4.0 * 10000 * 9;
}
BENCHMARK(BM_Rank10000Frames4Targets)->Unit(benchmark::kMicrosecond);

// The bundled sample apartment's hand-held walk (231 frames through four
// rooms) repeated to 10,000 frames: a walk where each target is out of range
// or behind the camera most of the time, as in a real multi-room video.
void BM_Rank10000FramesSampleWalk4Targets(benchmark::State& state) {
  auto scenes = graft::scene::load_scene_file(std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json");
  graft::scene::SceneBuilder repeated(scenes.front());
  const std::vector<graft::scene::Frame> walk = std::as_const(repeated).frames().to_vector();
  repeated.frames().clear();
  for (int t = 0; t < 10000; ++t) {
    graft::scene::Frame f = walk[t % walk.size()];
    f.index = t;
    f.timestamp = 0.25 * t;
    repeated.frames().push_back(f);
  }
  for (auto& o : repeated.objects()) o.visible_frames_given = false;  // the geometric gate alone
  repeated.vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>();
  const graft::scene::Scene scene = std::move(repeated).build();
  const auto targets = graft::ego::resolve_targets(scene, {}, {"sofa", "tv", "bed", "fridge"});
  const graft::ego::Params params;
  size_t candidates = 0;
  for (auto _ : state) {
    const auto ranking = graft::ego::rank_frames(scene, targets, params);
    candidates = ranking.candidate_frames;
    benchmark::DoNotOptimize(ranking.frames.data());
  }
  state.counters["candidate_frames"] = static_cast<double>(candidates);
}
BENCHMARK(BM_Rank10000FramesSampleWalk4Targets)->Unit(benchmark::kMicrosecond);

void BM_ScoreOneView(benchmark::State& state) {
  const auto scene = circling_scene(1);
  const graft::ego::Params params;
  for (auto _ : state) {
    benchmark::DoNotOptimize(graft::ego::score_view(scene->objects()[0].box, scene->frames()[0].camera, params));
  }
}
BENCHMARK(BM_ScoreOneView)->Unit(benchmark::kNanosecond);

void BM_AppearanceOrder4Classes10000Frames(benchmark::State& state) {
  const auto scene = circling_scene(10000);
  const graft::ego::Params params;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        graft::ego::appearance_order(*scene, {"table", "stove", "sofa", "refrigerator"}, params).classes.size());
  }
}
BENCHMARK(BM_AppearanceOrder4Classes10000Frames)->Unit(benchmark::kMicrosecond);

void BM_VisibleFrameSets4Objects10000Frames(benchmark::State& state) {
  auto scene = circling_scene(10000);
  const graft::ego::Params params;
  for (auto _ : state) {
    const auto sets = graft::ego::compute_visible_frames(*scene, params);
    benchmark::DoNotOptimize(sets[0].size());
  }
}
BENCHMARK(BM_VisibleFrameSets4Objects10000Frames)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
