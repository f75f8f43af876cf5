// The hierarchical 3D scene graph (building -> floor -> room -> object), posed
// camera frames, class-name matching, loading (native graft.scene/1 JSON, and
// importers for VSI-Bench meta, Spark-DSG and Matterport3D) and the immutable
// in-memory store.
#pragma once

#include <filesystem>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/error.h"
#include "common/implicit_sharing.h"
#include "common/json_limits.h"  // scene files' Limits; frames refused with InputError
#include "geometry/geometry.h"

namespace graft::scene {

using geometry::Mat3;
using geometry::OrientedBox;
using geometry::Vec2;
using geometry::Vec3;

struct BuildingNode {
  std::string id;
  std::string label = "building";
  OrientedBox box;
};

struct FloorNode {
  std::string id;
  std::string label = "floor";
  std::string building_id;
  OrientedBox box;
};

struct RoomNode {
  std::string id;
  std::string label = "room";
  std::string floor_id;
  OrientedBox box;
  std::vector<Vec2> polygon;          // floor polygon in world xy, optional
  std::optional<double> floor_area;   // given area (m^2), e.g. VSI-Bench room_size
};

struct ObjectNode {
  std::string id;
  std::string label;        // class label as written in the scene
  std::string class_key;    // ClassVocabulary::fold_spelling(label), filled by SceneBuilder::build
  std::string room_id;      // may be empty when the scene has no rooms
  OrientedBox box;
  Vec3 normal = Vec3::UnitZ();  // unit surface normal
  // Provenance of `normal`: true when the source file gives it, false when an
  // importer estimated it (VSI-Bench boxes carry none). Only a given normal may
  // decide an answer on its own (the rules backbone).
  bool normal_given = false;
  // Whether the source lists the frames that show the object (its V_i, kept
  // in Scene::visible_frames()); when it does, no frame outside that list
  // counts as showing it, whatever the geometry says.
  bool visible_frames_given = false;
  // The source's own extras (a colour, a detector's score, a category code), kept
  // as the JSON text the native format writes back; empty when there are none.
  std::string attributes;
};

struct Frame {
  int index = 0;
  double timestamp = 0.0;
  geometry::PinholeCamera camera;
  std::string image_path;  // relative to the scene file's folder
};

// Folds class names so "Trash_Bins", "trash bin" and "trash can" meet:
// lower case, '_'/'-' to spaces, simple plurals folded per word, then the
// synonym table maps the folded name to its canonical one.
class ClassVocabulary {
 public:
  ClassVocabulary() = default;
  // synonyms: alias -> canonical (both folded on insertion).
  explicit ClassVocabulary(const std::map<std::string, std::string>& synonyms);
  static ClassVocabulary with_default_synonyms();

  std::string fold(const std::string& name) const;  // the matching key
  static std::string fold_spelling(const std::string& name);  // case/space/plural only
  const std::map<std::string, std::string>& synonyms() const { return synonyms_; }

 private:
  std::map<std::string, std::string> synonyms_;
};

// Which content of a scene id a reply was computed on. The server's registry
// sets it when it publishes the scene: `counter` rises with every change of
// that id (1 for the first load) and never repeats, `hash` identifies the
// content. Zero and empty for a scene no registry has published.
struct SceneVersion {
  std::uint64_t counter = 0;
  std::string hash;  // 16 hex digits
  // "<counter>-<hash>", as in the X-Graft-Scene-Version header and If-Match.
  std::string text() const { return std::to_string(counter) + "-" + hash; }
  bool operator==(const SceneVersion& other) const { return counter == other.counter && hash == other.hash; }
};

// The frame indices that show one object (its V_i), in frame order.
using VisibleFrames = ChunkedSequence<int>;

// How the graph's objects were obtained, as the paper's tables tell runs
// apart: "ground_truth" (annotations) or "detected" (a detector's output, see
// scene/detections.h), with the detector and the settings that filtered it.
struct Perception {
  std::string setting = "ground_truth";
  std::string detector;                                   // e.g. "mask3d"; empty for ground truth
  // Thresholds, label space and counts, as the JSON object text the native
  // format writes back (opaque to the modules); empty when there are none.
  std::string parameters;
};

// A scene graph, immutable once built (SceneBuilder::build): its layers are
// private and read through the accessors below, so no reader can break the
// indexes or invariants build() established.
//
// Copying a Scene copies no node, frame or index: the layers, frames,
// visible-frame sets and indexes are implicitly shared (common/implicit_sharing.h),
// so a new version that only appends frames shares everything else with the
// old one.
class Scene {
 public:
  Scene() = default;  // the empty scene: no id, no nodes

  const std::string& id() const { return id_; }
  const SceneVersion& version() const { return version_; }
  // "graft.scene/1", "vsibench.meta", "spark_dsg.json", "mp3d.house"
  const std::string& source_format() const { return source_format_; }
  const std::filesystem::path& source_file() const { return source_file_; }
  const std::filesystem::path& base_dir() const { return base_dir_; }  // folder that image paths are relative to
  const std::string& dataset() const { return dataset_; }  // free text, e.g. "scannet"
  const Perception& perception() const { return perception_; }
  const std::optional<BuildingNode>& building() const { return building_; }
  const SharedVector<FloorNode>& floors() const { return floors_; }
  const SharedVector<RoomNode>& rooms() const { return rooms_; }
  const SharedVector<ObjectNode>& objects() const { return objects_; }
  // Chronological: indices increase, timestamps never go back.
  const ChunkedSequence<Frame>& frames() const { return frames_; }
  // V_i per object, parallel to `objects` (given by the source, or computed
  // by the ego module); may be shorter than `objects`: read it through
  // visible_frames_of. Beside the graph rather than in its nodes, so
  // appending frames extends the sets without copying a node.
  const SharedVector<VisibleFrames>& visible_frames() const { return visible_frames_; }
  // Class key -> count given by the source.
  const SharedMap<std::map<std::string, int>>& declared_counts() const { return declared_counts_; }
  // Class key (folded spelling) -> object positions in `objects`.
  const SharedMap<std::map<std::string, std::vector<size_t>>>& class_index() const { return class_index_; }
  const std::shared_ptr<const ClassVocabulary>& vocabulary() const { return vocabulary_; }
  // Node id -> position in its layer's vector.
  const SharedMap<std::unordered_map<std::string, size_t>>& floor_positions() const { return floor_positions_; }
  const SharedMap<std::unordered_map<std::string, size_t>>& room_positions() const { return room_positions_; }
  const SharedMap<std::unordered_map<std::string, size_t>>& object_positions() const { return object_positions_; }

  // The object's V_i (empty when neither given nor computed). `object` is one
  // of this scene's objects, or one with the id of one of them.
  const VisibleFrames& visible_frames_of(const ObjectNode& object) const;
  // The position of `object` in `objects` (as for visible_frames_of); throws
  // NotFound when the scene has no object with its id.
  size_t position_of(const ObjectNode& object) const;

  // Lookups by id for every layer, through the id index (Spark-DSG's
  // hasNode / findNode / getNode): has_ -> whether it is there, find_ -> the
  // node or nullptr, get_ -> the node or NotFound naming the id and the scene.
  bool has_building(const std::string& building_id) const;
  const BuildingNode* find_building(const std::string& building_id) const;
  const BuildingNode& get_building(const std::string& building_id) const;
  bool has_floor(const std::string& floor_id) const;
  const FloorNode* find_floor(const std::string& floor_id) const;
  const FloorNode& get_floor(const std::string& floor_id) const;
  bool has_room(const std::string& room_id) const;
  const RoomNode* find_room(const std::string& room_id) const;
  const RoomNode& get_room(const std::string& room_id) const;
  bool has_object(const std::string& object_id) const;
  const ObjectNode* find_object(const std::string& object_id) const;
  const ObjectNode& get_object(const std::string& object_id) const;
  const Frame* find_frame(int index) const;
  // A file named relative to the scene's folder (e.g. a frame image), resolved
  // through symlinks; nothing when it resolves outside that folder or is absent.
  // Every reader of scene files goes through this, so none can escape the folder.
  std::optional<std::filesystem::path> resolve_inside(const std::string& relative_path) const;

  // The class keys a name refers to: its folded spelling when the scene has it,
  // else every scene class with the same canonical name under the synonyms.
  std::vector<std::string> resolve_class_keys(const std::string& name) const;
  bool has_class(const std::string& name) const;
  // Every instance of a class; throws NotFound listing the scene's classes.
  std::vector<const ObjectNode*> instances_of(const std::string& name) const;
  // The single instance of a class, or of an object id; throws BadArgument
  // listing the ids when the class has several instances.
  const ObjectNode& single_instance(const std::string& name_or_id) const;
  // Class labels (first spelling seen) with instance counts, sorted by label.
  std::vector<std::pair<std::string, int>> class_counts() const;
  // Count of a class key: the source's declared count when given, else instances.
  int count_of(const std::string& class_key) const;
  // Instance label as in the paper's prompts: "chair#2" (1-based within class),
  // plain "stove" when the class has one instance.
  std::string instance_label(const ObjectNode& object) const;

 private:
  friend class SceneBuilder;

  std::string id_;
  SceneVersion version_;
  std::string source_format_;
  std::filesystem::path source_file_;
  std::filesystem::path base_dir_;
  std::string dataset_;
  Perception perception_;
  std::optional<BuildingNode> building_;
  SharedVector<FloorNode> floors_;
  SharedVector<RoomNode> rooms_;
  SharedVector<ObjectNode> objects_;
  ChunkedSequence<Frame> frames_;
  SharedVector<VisibleFrames> visible_frames_;
  SharedMap<std::map<std::string, int>> given_counts_;     // as the source spelled the labels
  SharedMap<std::map<std::string, int>> declared_counts_;  // given_counts_ by class key
  SharedMap<std::map<std::string, std::vector<size_t>>> class_index_;
  std::shared_ptr<const ClassVocabulary> vocabulary_;
  SharedMap<std::unordered_map<std::string, size_t>> floor_positions_, room_positions_, object_positions_;
};

using ScenePtr = std::shared_ptr<const Scene>;

// The one writer of scenes: a loader (or a new version's maker) fills the
// layers through the mutable accessors, named as Scene's, then build()
// indexes them, checks the invariants and yields the immutable Scene.
// Started from a built scene, the builder shares all of it, and build()
// re-indexes only the layers written since (appending frames copies no node).
class SceneBuilder {
 public:
  SceneBuilder() = default;
  // A new version of `base`: its layers, shared; the version cleared (the
  // registry that publishes the result sets it).
  explicit SceneBuilder(const Scene& base);

  std::string& id() { return scene_.id_; }
  SceneVersion& version() { return scene_.version_; }
  std::string& source_format() { return scene_.source_format_; }
  std::filesystem::path& source_file() { return scene_.source_file_; }
  std::filesystem::path& base_dir() { return scene_.base_dir_; }
  std::string& dataset() { return scene_.dataset_; }
  Perception& perception() { return scene_.perception_; }
  std::optional<BuildingNode>& building() { return scene_.building_; }
  SharedVector<FloorNode>& floors() { return scene_.floors_; }
  SharedVector<RoomNode>& rooms() { return scene_.rooms_; }
  SharedVector<ObjectNode>& objects() { return scene_.objects_; }
  ChunkedSequence<Frame>& frames() { return scene_.frames_; }
  SharedVector<VisibleFrames>& visible_frames() { return scene_.visible_frames_; }
  // Label as the source spells it -> count; build() folds the labels to class keys.
  SharedMap<std::map<std::string, int>>& declared_counts() { return scene_.given_counts_; }
  // Matches class names (resolve_class_keys); none: an empty vocabulary.
  std::shared_ptr<const ClassVocabulary>& vocabulary() { return scene_.vocabulary_; }

  // The same, for reading a builder without detaching what it shares.
  const std::string& id() const { return scene_.id_; }
  const SharedVector<FloorNode>& floors() const { return scene_.floors_; }
  const SharedVector<RoomNode>& rooms() const { return scene_.rooms_; }
  const SharedVector<ObjectNode>& objects() const { return scene_.objects_; }
  const ChunkedSequence<Frame>& frames() const { return scene_.frames_; }
  const SharedVector<VisibleFrames>& visible_frames() const { return scene_.visible_frames_; }
  const Frame* find_frame(int index) const { return scene_.find_frame(index); }

  // Appends frames after the last: the first index must exceed it and
  // timestamps must not go back; an empty list is refused. Errors are
  // json_input::InputError naming `pointer`/<i>/index or /timestamp.
  void append_frames(std::vector<Frame> frames, const std::string& pointer = "/frames");

  // Indexes (class keys, class index, id index, declared counts by class key)
  // and checks the invariants every reader relies on: ids unique within each
  // layer, parents present, frames chronological, no more visible-frame sets
  // than objects (a set's position is its object's). A broken one
  // is a loader's bug: Error(Internal) naming it. Built from an rvalue, the
  // builder hands its layers over; otherwise it keeps them for more writes.
  Scene build() &&;
  Scene build() const&;
  ScenePtr build_shared() const;

 private:
  Scene scene_;
  Scene base_;  // the scene this one started from (empty for a new one): what it shares needs no re-check
};

// A new version of `scene`, sharing all of it, with class names matched by
// `vocabulary`, or with other visible-frame sets (e.g. the ego module's
// compute_visible_frames). Both built by SceneBuilder; the version is cleared.
Scene with_vocabulary(const Scene& scene, std::shared_ptr<const ClassVocabulary> vocabulary);
Scene with_visible_frames(const Scene& scene, SharedVector<VisibleFrames> sets);

// A scene file that could not be loaded: which file, where in it, and why.
struct LoadFailure {
  std::string file;
  std::string json_path;  // e.g. "/objects/3/extents/1"
  std::string problem;
  size_t line = 0;        // 1-based line of a text (non-JSON) file; 0 when not known
  std::string message() const;
};

// Thrown by the parsers; carries the LoadFailure.
class SceneFormatError : public Error {
 public:
  explicit SceneFormatError(LoadFailure failure)
      : Error(ErrorKind::BadArgument, failure.message()), failure_(std::move(failure)) {}
  const LoadFailure& failure() const { return failure_; }

 private:
  LoadFailure failure_;
};

// What one file yielded: the scenes that parsed and, for files holding many
// scenes, the ones that did not (one bad scene never stops the others).
struct ParsedFile {
  std::vector<Scene> scenes;
  std::vector<LoadFailure> failures;
};
// Reads and parses a file within `limits` (json_input::parse; a Matterport3D
// .house file, detected by its first line, within max_array_items lines), collecting
// per-scene failures. Throws SceneFormatError for I/O errors, JSON the reader
// refuses (syntax, depth, sizes, non-finite numbers) and unknown formats.
// A manifest's paths stay inside scene_manifest.h's manifest_root(file, scenes_root).
ParsedFile read_scene_file(const std::filesystem::path& file, const json_input::Limits& limits = {},
                           const std::filesystem::path& scenes_root = {});
// Strict: every scene in the file, or SceneFormatError for the first bad one.
std::vector<Scene> load_scene_file(const std::filesystem::path& file,
                                   const json_input::Limits& limits = {});
// The native document without its frames, as compact JSON text: the scene
// graph the serialized-graph baseline gives a model. The whole document is
// written by the wire layer (wire::to_json).
std::string native_graph_text(const Scene& scene);

// A new version of `base` with `frames` appended after its own, sharing
// base's graph, frames, visible-frame sets and indexes (nothing is copied;
// the ego module's extend_visible_frames then extends the sets). The first
// new index must exceed base's last and timestamps must not go back; an empty
// list is refused. Errors are json_input::InputError naming `pointer`/<i>/index
// or /timestamp (`pointer`: where the frames came from in the request). The
// version is cleared: the registry that publishes the result sets it.
Scene with_frames_appended(const Scene& base, std::vector<Frame> frames, const std::string& pointer = "/frames");

struct StoreOptions {
  std::shared_ptr<const ClassVocabulary> vocabulary;
  // Called for every scene once indexed: its visible-frame sets, those the
  // source gives kept and the others computed (the ego module's
  // compute_visible_frames); may be empty.
  std::function<SharedVector<VisibleFrames>(const Scene&)> complete_scene;
  json_input::Limits json_limits;  // for every scene file (config limits.scene_json)
  // A manifest in this folder may name paths anywhere in it; empty: only in
  // the manifest's own folder (scene_manifest.h).
  std::filesystem::path scenes_root;
};

// What a folder walk loads: JSON scene files and Matterport3D house files, not
// the label-space files (*.labelspace.json) that sit beside Spark-DSG graphs.
bool is_scene_file_name(const std::filesystem::path& path);
// Every *.json and *.house file under each folder given (recursively, sorted)
// and every file given; a path that is neither is added to `failures`.
std::vector<std::filesystem::path> find_scene_files(const std::vector<std::filesystem::path>& paths,
                                                    std::vector<LoadFailure>& failures);
// The scenes of one file, indexed and completed (options.complete_scene),
// ready to share; whatever fails (the file, or one of its scenes) is listed in
// failures, never thrown.
ParsedFile load_ready_scenes(const std::filesystem::path& file, const StoreOptions& options);

// All loaded scenes, immutable once built. Shared read-only by requests.
class SceneStore {
 public:
  // Loads every file given, and every *.json and *.house file under each folder given
  // (recursively). One bad file never stops the others: it is listed in failures().
  static std::shared_ptr<const SceneStore> load(const std::vector<std::filesystem::path>& paths,
                                                const StoreOptions& options);

  ScenePtr find(const std::string& scene_id) const;  // nullptr if absent
  ScenePtr get(const std::string& scene_id) const;   // throws NotFound
  const std::map<std::string, ScenePtr>& scenes() const { return scenes_; }
  const std::vector<LoadFailure>& failures() const { return failures_; }
  double load_seconds() const { return load_seconds_; }

 private:
  std::map<std::string, ScenePtr> scenes_;
  std::vector<LoadFailure> failures_;
  double load_seconds_ = 0.0;
};

}  // namespace graft::scene
