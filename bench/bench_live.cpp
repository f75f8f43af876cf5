// What a live-scene write costs: validating and swapping in a 200-object
// scene through the server's registry (stage the upload in its folder, read it
// with the loader, index it, compute its visible-frame sets, hash it, publish
// a new catalog), with and without posed frames.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "ego/ego.h"
#include "scene_registry.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// 200 objects of 20 classes on a grid over four rooms, plus the sample
// apartment's frames when `with_frames`.
std::string scene_document(bool with_frames) {
  json objects = json::array();
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 + (i % 20) * 0.45, y = 0.5 + (i / 20) * 0.7;
    objects.push_back({{"id", "o" + std::to_string(i)},
                       {"class", "class " + std::to_string(i % 20)},
                       {"room", "r" + std::to_string((x > 4.5) + 2 * (y > 3.5))},
                       {"box", {{"center", {x, y, 0.4}}, {"extents", {0.4, 0.3, 0.8}}, {"rotation", {1, 0, 0, 0}}}},
                       {"normal", {0, 0, 1}}});
  }
  json rooms = json::array();
  for (int r = 0; r < 4; ++r) {
    rooms.push_back({{"id", "r" + std::to_string(r)},
                     {"class", "room"},
                     {"box", {{"center", {2.25 + 4.5 * (r % 2), 1.75 + 3.5 * (r / 2), 1.3}},
                              {"extents", {4.5, 3.5, 2.6}},
                              {"rotation", {1, 0, 0, 0}}}}});
  }
  json doc = {{"format", "graft.scene/1"}, {"scene_id", "bench"}, {"rooms", rooms}, {"objects", objects}};
  if (with_frames) {
    std::ifstream in(std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json");
    json sample = json::parse(in);
    for (auto& frame : sample["frames"]) frame.erase("image");
    doc["frames"] = sample["frames"];
  }
  return doc.dump();
}

void put_scene(benchmark::State& state, bool with_frames) {
  graft::server::UploadSettings settings;
  settings.data_dir = fs::temp_directory_path() / "graft-bench-live";
  settings.max_scene_bytes = std::uintmax_t{1} << 30;
  settings.store.complete_scene = [](const graft::scene::Scene& s) { return graft::ego::compute_visible_frames(s, {}); };
  graft::server::SceneRegistry registry(settings);
  registry.start_loading({});
  while (!registry.catalog()) {
  }
  const std::string document = scene_document(with_frames);
  for (auto _ : state) {
    benchmark::DoNotOptimize(registry.put("bench", document, false, {}));
  }
  state.counters["frames"] = static_cast<double>(registry.scene("bench")->frames().size());
  state.counters["live_versions"] = static_cast<double>(registry.live_versions());
}

void BM_PutScene200Objects(benchmark::State& state) { put_scene(state, false); }
void BM_PutScene200ObjectsWithSampleFrames(benchmark::State& state) { put_scene(state, true); }
BENCHMARK(BM_PutScene200Objects)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PutScene200ObjectsWithSampleFrames)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
