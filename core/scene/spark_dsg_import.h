// Importer for 3D scene graphs written by Spark-DSG's JSON serialisation
// (DynamicSceneGraph.save(path.json), as Hydra writes them).
//
// What becomes of each layer:
//  - objects (ObjectNodeAttributes): objects, with their bounding box (AABB,
//    yaw-rotated RAABB or OBB; legacy min/max or newer `dimensions`), named
//    through the graph's label space; unnamed labels keep `label_<n>`.
//  - rooms: rooms; a room's box bounds its places and objects (Hydra writes
//    rooms with no box of their own).
//  - buildings: the building; its edges to rooms are containment.
//  - places: not nodes of ours, but an object's place edge and that place's
//    room edge say which room holds the object.
//  - agents: posed frames without images, in timestamp order.
// Label space: the graph's own metadata ("labelspaces": {"_l2p0": ..., "_l4p0":
// ...}) or, when the graph has none, a file `<graph stem>.labelspace.json`
// beside it holding the same "labelspaces" object.
#pragma once

#include <filesystem>

#include "common/json_input.h"  // the parsed document these read
#include "scene/scene.h"

namespace graft::scene {

// A JSON document with Spark-DSG's shape: "nodes" and "edges" arrays and its
// layer list ("layer_ids", or "layer_keys" in newer versions).
bool looks_like_spark_dsg(const nlohmann::json& document);

// The scene of one graph (id: the file's stem). Throws json_input::InputError
// with the JSON pointer of the value at fault.
Scene parse_spark_dsg(const nlohmann::json& document, const std::filesystem::path& file);

// The sidecar label-space file of a graph file (which need not exist).
std::filesystem::path spark_dsg_label_space_file(const std::filesystem::path& graph_file);

}  // namespace graft::scene
