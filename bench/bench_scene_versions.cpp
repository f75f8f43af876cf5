// What a live scene's writes cost before the registry swaps the new version
// in: appending 100 posed frames (with their visible-frame sets) to a
// 10,000-frame scene, against rebuilding that scene; and reading, validating,
// indexing and computing the visible-frame sets of a 200-object scene
// document (a PUT).
#include <benchmark/benchmark.h>

#include <string>
#include <utility>

#include "common/json_input.h"
#include "ego/ego.h"
#include "scene/scene_documents.h"
#include "wire/wire.h"

namespace {

using graft::scene::Frame;
using graft::scene::Scene;

// The bundled apartment walk (231 frames) repeated to `frames` frames, its
// objects' sets computed by the gate.
Scene apartment_walk(int frames) {
  auto scenes = graft::scene::load_scene_file(std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json");
  graft::scene::SceneBuilder scene(scenes.front());
  const std::vector<Frame> walk = std::as_const(scene).frames().to_vector();
  scene.frames().clear();
  for (int t = 0; t < frames; ++t) {
    Frame f = walk[t % walk.size()];
    f.index = t;
    f.timestamp = 0.25 * t;
    scene.frames().push_back(f);
  }
  for (auto& o : scene.objects()) o.visible_frames_given = false;
  scene.vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>();
  const Scene built = std::move(scene).build();
  return graft::scene::with_visible_frames(built, graft::ego::compute_visible_frames(built, graft::ego::Params()));
}

// Frames `first`.. `first + count` of the walk continued, as a POST body's "frames" array.
nlohmann::json more_frames(const Scene& walk, int first, int count) {
  graft::scene::SceneBuilder page;
  for (int t = first; t < first + count; ++t) {
    Frame f = walk.frames()[static_cast<size_t>(t) % 231];
    f.index = t;
    f.timestamp = 0.25 * t;
    page.frames().push_back(f);
  }
  return graft::wire::to_json(std::move(page).build())["frames"];
}

// The published 10,000-frame scene and a body of 100 more frames for it.
struct AppendWorkload {
  std::shared_ptr<const Scene> base = std::make_shared<const Scene>(apartment_walk(10000));
  nlohmann::json body = {{"frames", more_frames(*base, 10000, 100)}};
  graft::ego::Params params;
};

// One measured step each, out of line so callgrind can count it alone
// (--toggle-collect='*append_version*' and so on).
__attribute__((noinline)) Scene append_version(const AppendWorkload& work) {
  const graft::json_input::Reader frames = graft::json_input::Reader(work.body).field("frames");
  const Scene next = graft::scene::with_frames_appended(*work.base, graft::scene::parse_frames(frames));
  return graft::scene::with_visible_frames(next, graft::ego::extend_visible_frames(next, work.base->frames().size(), work.params));
}

void BM_Append100FramesTo10000FrameScene(benchmark::State& state) {
  const AppendWorkload work;
  for (auto _ : state) benchmark::DoNotOptimize(append_version(work).frames().size());
  state.counters["objects"] = static_cast<double>(work.base->objects().size());
}
BENCHMARK(BM_Append100FramesTo10000FrameScene)->Unit(benchmark::kMicrosecond);

// The same new version the way a copy would build it: every frame and node
// copied, every set computed again over the 10,100 frames.
__attribute__((noinline)) Scene rebuild_version(const AppendWorkload& work) {
  const graft::json_input::Reader frames = graft::json_input::Reader(work.body).field("frames");
  graft::scene::SceneBuilder next;
  next.objects() = std::vector<graft::scene::ObjectNode>(work.base->objects().get());
  next.vocabulary() = work.base->vocabulary();
  std::vector<Frame> all = work.base->frames().to_vector();
  for (Frame& f : graft::scene::parse_frames(frames)) all.push_back(std::move(f));
  next.frames() = std::move(all);
  const Scene built = std::move(next).build();
  return graft::scene::with_visible_frames(built, graft::ego::compute_visible_frames(built, work.params));
}

void BM_Rebuild10100FrameSceneFromScratch(benchmark::State& state) {
  const AppendWorkload work;
  for (auto _ : state) benchmark::DoNotOptimize(rebuild_version(work).frames().size());
}
BENCHMARK(BM_Rebuild10100FrameSceneFromScratch)->Unit(benchmark::kMicrosecond);

// The apartment document with its 34 objects cloned (shifted 1 cm per copy,
// new ids) to 200 objects, without given visible-frame sets, as text.
std::string scene_document_200_objects() {
  auto scenes = graft::scene::load_scene_file(std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json");
  nlohmann::json doc = graft::wire::to_json(scenes.front());
  const nlohmann::json originals = doc["objects"];
  doc["objects"] = nlohmann::json::array();
  for (size_t i = 0; doc["objects"].size() < 200; ++i) {
    nlohmann::json object = originals[i % originals.size()];
    object.erase("visible_frames");
    object["id"] = object["id"].get<std::string>() + "_" + std::to_string(i);
    object["box"]["center"][0] = object["box"]["center"][0].get<double>() + 0.01 * static_cast<double>(i / originals.size());
    doc["objects"].push_back(object);
  }
  return doc.dump();
}

__attribute__((noinline)) Scene put_document(const std::string& text,
                                             const std::shared_ptr<const graft::scene::ClassVocabulary>& vocabulary) {
  const nlohmann::json document = graft::json_input::parse(text);
  graft::scene::ParsedFile parsed = graft::scene::parse_scenes(document, "put.json");
  const Scene scene = graft::scene::with_vocabulary(parsed.scenes.front(), vocabulary);
  return graft::scene::with_visible_frames(scene, graft::ego::compute_visible_frames(scene, graft::ego::Params()));
}

void BM_PutScene200ObjectsParseValidateIndexVisibility(benchmark::State& state) {
  const std::string text = scene_document_200_objects();
  const auto vocabulary = std::make_shared<const graft::scene::ClassVocabulary>(
      graft::scene::ClassVocabulary::with_default_synonyms());
  size_t frames = 0;
  for (auto _ : state) {
    const Scene scene = put_document(text, vocabulary);
    frames = scene.frames().size();
    benchmark::DoNotOptimize(scene.visible_frames().size());
  }
  state.counters["document_bytes"] = static_cast<double>(text.size());
  state.counters["frames"] = static_cast<double>(frames);
}
BENCHMARK(BM_PutScene200ObjectsParseValidateIndexVisibility)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
