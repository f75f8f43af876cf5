// The scene loader: one scene file in any format detected by content (native,
// VSI-Bench meta, Spark-DSG JSON, Matterport3D .house), through SceneStore::load
// exactly as the server loads it, visible-frame completion included.
//
// The loader reads files only, so each input is written to one temp file.
// Checked: load never throws (a bad file is listed under failures, naming the
// file, or for a manifest a file it lists inside its folder); a file yields scenes or failures, never nothing; every loaded scene
// survives writing it in the native format and parsing it back.
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "ego/ego.h"
#include "fuzz_support.h"
#include "scene/scene_documents.h"
#include "wire/wire.h"

using namespace graft;
using graft::fuzz::fail;

namespace {

// A file of this process's own, on a RAM disk when there is one; its folder
// is removed at exit (the path is never destroyed, so the handler can read it).
const std::filesystem::path& scene_file() {
  static const std::filesystem::path* const file = [] {
    const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    const std::filesystem::path folder = dir / ("graft_fuzz_scene_" + std::to_string(getpid()));
    std::filesystem::create_directories(folder);
    auto* f = new std::filesystem::path(folder / "scene.json");
    std::atexit([] { std::error_code ignored; std::filesystem::remove_all(scene_file().parent_path(), ignored); });
    return f;
  }();
  return *file;
}

void check_round_trip(const scene::Scene& scene) {
  const std::string native = wire::to_json(scene).dump();
  scene::ParsedFile again;
  try {
    again = scene::parse_scenes(nlohmann::json::parse(native), scene_file());
  } catch (const std::exception& e) {
    fail("scene '" + scene.id() + "' does not load back from its native JSON: " + e.what());
  }
  if (!again.failures.empty()) fail("native JSON of '" + scene.id() + "' fails: " + again.failures[0].message());
  if (again.scenes.size() != 1 || again.scenes[0].objects().size() != scene.objects().size())
    fail("native JSON of '" + scene.id() + "' loads back different objects");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(scene_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) fail("cannot write the temp scene file");
  }
  scene::StoreOptions options;
  options.complete_scene = [](const scene::Scene& s) { return ego::compute_visible_frames(s, ego::Params{}); };
  const auto store = scene::SceneStore::load({scene_file()}, options);
  if (store->scenes().empty() && store->failures().empty()) fail("the file yielded neither scenes nor failures");
  for (const scene::LoadFailure& failure : store->failures()) {
    // A manifest's failure may name a file it lists, which is confined to the manifest's folder.
    const auto relative = std::filesystem::path(failure.file).lexically_normal().lexically_relative(scene_file().parent_path());
    if (failure.file != scene_file().string() && (relative.empty() || *relative.begin() == ".."))
      fail("a failure does not name the file or one inside its folder: " + failure.message());
  }
  for (const auto& [id, scene] : store->scenes()) check_round_trip(*scene);
  return 0;
}
