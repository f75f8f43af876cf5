#include "fuzz_support.h"

#include "ego/ego.h"

namespace graft::fuzz {

const scene::Scene& sample_scene() {
  static const scene::ScenePtr scene = [] {
    scene::StoreOptions options;
    options.complete_scene = [](const scene::Scene& s) { return ego::compute_visible_frames(s, ego::Params{}); };
    const auto store = scene::SceneStore::load({GRAFT_SAMPLE_DIR}, options);
    if (store->scenes().size() != 1) fail("the sample folder must hold exactly one scene");
    return store->scenes().begin()->second;
  }();
  return *scene;
}

std::vector<std::string> split_lines(std::string_view text, size_t max_parts) {
  std::vector<std::string> parts;
  while (parts.size() + 1 < max_parts) {
    const size_t end = text.find('\n');
    if (end == std::string_view::npos) break;
    parts.emplace_back(text.substr(0, end));
    text.remove_prefix(end + 1);
  }
  parts.emplace_back(text);
  return parts;
}

}  // namespace graft::fuzz
