// Private to core: the scene module's functions on whole JSON documents, the
// parser that detects a document's format and the native format's writer. The
// wire layer writes replies with them; core/scene's importers parse with them.
#pragma once

#include <filesystem>

#include "common/json_input.h"  // the parsed documents these read and write
#include "scene/scene.h"

namespace graft::scene {

// Parses one JSON document; detects the format by content (native "format":
// "graft.scene/1", VSI-Bench meta: scene id -> {object_bbox, ...}, or a
// Spark-DSG scene graph: nodes, edges and layer list).
// Throws SceneFormatError only when the document as a whole is unusable.
ParsedFile parse_scenes(const nlohmann::json& document, const std::filesystem::path& file);

// The native format (graft.scene/1) of a scene, and of its perception.
nlohmann::json to_native_json(const Scene& scene);
nlohmann::json to_native_json(const Perception& perception);

}  // namespace graft::scene
