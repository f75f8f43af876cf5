// The content hash in a scene's version (scene::SceneVersion): the first 16
// hex digits of a SHA-256. A scene's hash covers its native graft.scene/1
// document (the graph, the frames and any given visible-frame sets; not the
// sets computed at load, which follow from the rest), so the same content
// loaded from any format or file gets the same hash. A version that appends
// frames chains the previous hash with the appended frames' own document,
// so the hash never needs the whole scene again.
#pragma once

#include <string>
#include <string_view>

#include "scene/scene.h"

namespace graft::server {

std::string content_hash(const scene::Scene& scene);
std::string chained_hash(const std::string& previous, std::string_view appended);

}  // namespace graft::server
