// The scene's JSON: the native format's writer lives beside its reader in
// core/scene (the importers parse their files there); this is its door out.
#include "scene/scene_documents.h"
#include "wire/wire.h"

namespace graft::wire {

nlohmann::json to_json(const scene::Scene& scene) { return scene::to_native_json(scene); }

nlohmann::json to_json(const scene::Perception& perception) { return scene::to_native_json(perception); }

nlohmann::json to_json(const scene::LoadFailure& failure) {
  nlohmann::json out = {{"file", failure.file}, {"json_path", failure.json_path}, {"problem", failure.problem}};
  if (failure.line > 0) out["line"] = failure.line;
  return out;
}

}  // namespace graft::wire
