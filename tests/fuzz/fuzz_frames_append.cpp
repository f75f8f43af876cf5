// Appending frames as POST /v1/scenes/{scene_id}/frames does: the body read
// within the scene limits, its frames parsed, appended to the sample
// apartment and its visible-frame sets extended to them.
//
// Checked: a refusal is a json_input::InputError or a graft::Error 400 and
// leaves the sample untouched; an accepted append keeps every old frame,
// adds exactly the new ones after them, and its incrementally extended
// visible-frame sets equal the sets computed from scratch on the whole result.
#include "common/json_input.h"
#include "ego/ego.h"
#include "fuzz_support.h"
#include "scene/scene_documents.h"

using namespace graft;
using graft::fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const scene::Scene& base = fuzz::sample_scene();
  const size_t base_frames = base.frames().size();
  json_input::Limits limits;
  limits.max_array_items = 64;  // enough to append many frames, few enough to stay fast
  scene::Scene appended;
  size_t added = 0;
  try {
    const nlohmann::json body = json_input::parse(fuzz::as_text(data, size), limits);
    const json_input::Reader root(body);
    root.allow_only({"frames"});
    std::vector<scene::Frame> frames = scene::parse_frames(root.field("frames"));
    added = frames.size();
    appended = scene::with_frames_appended(base, std::move(frames));
  } catch (const json_input::InputError&) {
    return 0;
  } catch (const Error& e) {
    if (e.kind() != graft::ErrorKind::BadArgument) fail(std::string("a refusal that is not a 400: ") + e.what());
    return 0;
  }
  if (base.frames().size() != base_frames) fail("the append changed the base scene's frames");
  if (appended.frames().size() != base_frames + added) fail("the appended scene lost or gained frames");
  for (size_t i = 0; i < base_frames; ++i) {
    if (appended.frames()[i].index != base.frames()[i].index) fail("an old frame moved");
  }
  const ego::Params params;
  scene::Scene from_scratch = appended;
  appended = graft::scene::with_visible_frames(appended, ego::extend_visible_frames(appended, base_frames, params));
  from_scratch = graft::scene::with_visible_frames(from_scratch, ego::compute_visible_frames(from_scratch, params));
  for (const auto& object : appended.objects()) {
    if (appended.visible_frames_of(object).to_vector() != from_scratch.visible_frames_of(object).to_vector())
      fail("the extended visible-frame set of " + object.id + " differs from the set computed from scratch");
  }
  return 0;
}
