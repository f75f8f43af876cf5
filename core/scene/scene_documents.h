// The scene module's functions on parsed JSON documents, kept out of scene.h
// so that no public module header reaches JSON: the parser that detects a
// document's format, the native format's writer and its frames reader.
// core/scene's loaders parse with them; at the edge, the wire layer writes
// replies and the server reads appended frames with them.
#pragma once

#include <filesystem>
#include <vector>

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

// Posed frames in the native format's frame shape, from the array `frames`
// (e.g. the "frames" of a request body): each frame's index must exceed the
// one before it and its timestamp must not be earlier. Throws
// json_input::InputError with the pointer of the value at fault.
std::vector<Frame> parse_frames(const json_input::Reader& frames);

}  // namespace graft::scene
