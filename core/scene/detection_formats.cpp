// The detectors' files read as they write them (see detections.h for the
// sources followed), and the label spaces their label ids index.
#include <array>
#include <cmath>

#include "scene/detections.h"
#include "scene/import_support.h"

namespace graft::scene {
namespace {

using detail::TextRecord;
using json_input::Reader;

// ScanNet's benchmark ids and names (scannet200_constants.py,
// VALID_CLASS_IDS_20 / CLASS_LABELS_20 and VALID_CLASS_IDS_200 / CLASS_LABELS_200).
constexpr std::array<int, 20> kScanNet20Ids = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 16, 24, 28, 33, 34, 36, 39};
const char* const kScanNet20Labels[] = {
    "wall", "floor", "cabinet", "bed", "chair", "sofa", "table", "door", "window", "bookshelf", "picture",
    "counter", "desk", "curtain", "refrigerator", "shower curtain", "toilet", "sink", "bathtub", "otherfurniture"};

constexpr std::array<int, 200> kScanNet200Ids = {
    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 14, 15, 16, 17, 18, 19, 21, 22, 23, 24, 26, 27, 28, 29, 31, 32, 33, 34,
    35, 36, 38, 39, 40, 41, 42, 44, 45, 46, 47, 48, 49, 50, 51, 52, 54, 55, 56, 57, 58, 59, 62, 63, 64, 65, 66, 67,
    68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 82, 84, 86, 87, 88, 89, 90, 93, 95, 96, 97, 98, 99, 100,
    101, 102, 103, 104, 105, 106, 107, 110, 112, 115, 116, 118, 120, 121, 122, 125, 128, 130, 131, 132, 134, 136,
    138, 139, 140, 141, 145, 148, 154, 155, 156, 157, 159, 161, 163, 165, 166, 168, 169, 170, 177, 180, 185, 188,
    191, 193, 195, 202, 208, 213, 214, 221, 229, 230, 232, 233, 242, 250, 261, 264, 276, 283, 286, 300, 304, 312,
    323, 325, 331, 342, 356, 370, 392, 395, 399, 408, 417, 488, 540, 562, 570, 572, 581, 609, 748, 776, 1156,
    1163, 1164, 1165, 1166, 1167, 1168, 1169, 1170, 1171, 1172, 1173, 1174, 1175, 1176, 1178, 1179, 1180, 1181,
    1182, 1183, 1184, 1185, 1186, 1187, 1188, 1189, 1190, 1191};
const char* const kScanNet200Labels[] = {
    "wall", "chair", "floor", "table", "door", "couch", "cabinet", "shelf", "desk", "office chair", "bed", "pillow",
    "sink", "picture", "window", "toilet", "bookshelf", "monitor", "curtain", "book", "armchair", "coffee table",
    "box", "refrigerator", "lamp", "kitchen cabinet", "towel", "clothes", "tv", "nightstand", "counter", "dresser",
    "stool", "cushion", "plant", "ceiling", "bathtub", "end table", "dining table", "keyboard", "bag", "backpack",
    "toilet paper", "printer", "tv stand", "whiteboard", "blanket", "shower curtain", "trash can", "closet",
    "stairs", "microwave", "stove", "shoe", "computer tower", "bottle", "bin", "ottoman", "bench", "board",
    "washing machine", "mirror", "copier", "basket", "sofa chair", "file cabinet", "fan", "laptop", "shower",
    "paper", "person", "paper towel dispenser", "oven", "blinds", "rack", "plate", "blackboard", "piano",
    "suitcase", "rail", "radiator", "recycling bin", "container", "wardrobe", "soap dispenser", "telephone",
    "bucket", "clock", "stand", "light", "laundry basket", "pipe", "clothes dryer", "guitar", "toilet paper holder",
    "seat", "speaker", "column", "bicycle", "ladder", "bathroom stall", "shower wall", "cup", "jacket",
    "storage bin", "coffee maker", "dishwasher", "paper towel roll", "machine", "mat", "windowsill", "bar",
    "toaster", "bulletin board", "ironing board", "fireplace", "soap dish", "kitchen counter", "doorframe",
    "toilet paper dispenser", "mini fridge", "fire extinguisher", "ball", "hat", "shower curtain rod",
    "water cooler", "paper cutter", "tray", "shower door", "pillar", "ledge", "toaster oven", "mouse",
    "toilet seat cover dispenser", "furniture", "cart", "storage container", "scale", "tissue box",
    "light switch", "crate", "power outlet", "decoration", "sign", "projector", "closet door", "vacuum cleaner",
    "candle", "plunger", "stuffed animal", "headphones", "dish rack", "broom", "guitar case", "range hood",
    "dustpan", "hair dryer", "water bottle", "handicap bar", "purse", "vent", "shower floor", "water pitcher",
    "mailbox", "bowl", "paper bag", "alarm clock", "music stand", "projector screen", "divider",
    "laundry detergent", "bathroom counter", "object", "bathroom vanity", "closet wall", "laundry hamper",
    "bathroom stall door", "ceiling light", "trash bin", "dumbbell", "stair rail", "tube", "bathroom cabinet",
    "cd case", "closet rod", "coffee kettle", "structure", "shower head", "keyboard piano",
    "case of water bottles", "coat rack", "storage organizer", "folded chair", "fire alarm", "power strip",
    "calendar", "poster", "potted plant", "luggage", "mattress"};
static_assert(sizeof(kScanNet200Labels) / sizeof(kScanNet200Labels[0]) == kScanNet200Ids.size());
static_assert(sizeof(kScanNet20Labels) / sizeof(kScanNet20Labels[0]) == kScanNet20Ids.size());

// UniDet3D's class lists (classes_scannet, classes_arkitscenes,
// classes_scannetpp), spelled as written there but for its "showercurtrain".
const std::vector<std::string> kUniDet3dScanNet = {
    "cabinet", "bed", "chair", "sofa", "table", "door", "window", "bookshelf", "picture", "counter", "desk",
    "curtain", "refrigerator", "shower curtain", "toilet", "sink", "bathtub", "otherfurniture"};
const std::vector<std::string> kUniDet3dArkitScenes = {
    "cabinet", "refrigerator", "shelf", "stove", "bed", "sink", "washer", "toilet", "bathtub",
    "oven", "dishwasher", "fireplace", "stool", "chair", "table", "tv_monitor", "sofa"};
const std::vector<std::string> kUniDet3dScanNetpp = {
    "table", "door", "ceiling lamp", "cabinet", "blinds", "curtain", "chair", "storage cabinet", "office chair",
    "bookshelf", "whiteboard", "window", "box", "monitor", "shelf", "heater", "kitchen cabinet", "sofa", "bed",
    "trash can", "book", "plant", "blanket", "tv", "computer tower", "refrigerator", "jacket", "sink", "bag",
    "picture", "pillow", "towel", "suitcase", "backpack", "crate", "keyboard", "rack", "toilet", "printer",
    "poster", "painting", "microwave", "shoes", "socket", "bottle", "bucket", "cushion", "basket", "shoe rack",
    "telephone", "file folder", "laptop", "plant pot", "exhaust fan", "cup", "coat hanger", "light switch",
    "speaker", "table lamp", "kettle", "smoke detector", "container", "power strip", "slippers", "paper bag",
    "mouse", "cutting board", "toilet paper", "paper towel", "pot", "clock", "pan", "tap", "jar",
    "soap dispenser", "binder", "bowl", "tissue box", "whiteboard eraser", "toilet brush", "spray bottle",
    "headphones", "stapler", "marker"};

template <size_t N>
LabelSpace by_ids(const std::array<int, N>& ids, const char* const* labels) {
  LabelSpace space;
  for (size_t i = 0; i < N; ++i) space[ids[i]] = labels[i];
  return space;
}

LabelSpace by_index(const std::vector<std::string>& labels) {
  LabelSpace space;
  for (size_t i = 0; i < labels.size(); ++i) space[static_cast<long long>(i)] = labels[i];
  return space;
}

}  // namespace

std::vector<std::string> label_space_names() {
  return {"scannet20", "scannet200", "unidet3d_scannet", "unidet3d_arkitscenes", "unidet3d_scannetpp"};
}

std::optional<LabelSpace> named_label_space(const std::string& name) {
  if (name == "scannet20") return by_ids(kScanNet20Ids, kScanNet20Labels);
  if (name == "scannet200") return by_ids(kScanNet200Ids, kScanNet200Labels);
  if (name == "unidet3d_scannet") return by_index(kUniDet3dScanNet);
  if (name == "unidet3d_arkitscenes") return by_index(kUniDet3dArkitScenes);
  if (name == "unidet3d_scannetpp") return by_index(kUniDet3dScanNetpp);
  return std::nullopt;
}

bool is_structure_label(const std::string& label) {
  const std::string key = ClassVocabulary::fold_spelling(label);
  return key == "wall" || key == "floor" || key == "ceiling";
}

std::vector<MaskPrediction> read_mask_list(std::string_view text, const std::filesystem::path& file,
                                           size_t max_lines) {
  std::vector<MaskPrediction> out;
  detail::for_each_record(text, file, max_lines, [&](const TextRecord& r) {
    if (r.empty()) return;
    if (r.size() != 3) r.fail("expected 'pred_mask/<file>.txt <label_id> <confidence>', got " + std::to_string(r.size()) + " fields");
    MaskPrediction p{r.text(0), r.index(1), r.number(2), r.line()};
    if (p.label_id < 0) r.fail("label id must not be negative");
    if (p.confidence < 0 || p.confidence > 1) r.fail("confidence " + r.text(2) + " is outside [0, 1]");
    out.push_back(std::move(p));
  });
  return out;
}

namespace {

// The common case, "0\n" or "1\n" per vertex, read without splitting records;
// nothing when the text is anything else (the checked reader then names the line).
std::optional<std::vector<size_t>> plain_mask(std::string_view text, size_t vertex_count) {
  std::vector<size_t> selected;
  size_t values = 0, i = 0;
  while (i < text.size()) {
    if ((text[i] != '0' && text[i] != '1') || values == vertex_count) return std::nullopt;
    if (text[i] == '1') selected.push_back(values);
    ++values;
    ++i;
    if (i < text.size() && text[i] == '\r') ++i;
    if (i < text.size() && text[i] != '\n') return std::nullopt;
    ++i;
  }
  if (values != vertex_count) return std::nullopt;
  return selected;
}

}  // namespace

std::vector<size_t> read_mask(std::string_view text, const std::filesystem::path& file, size_t vertex_count) {
  if (auto plain = plain_mask(text, vertex_count)) return std::move(*plain);
  std::vector<size_t> selected;
  size_t values = 0;
  detail::for_each_record(text, file, vertex_count + 1, [&](const TextRecord& r) {
    if (r.empty()) {
      // np.savetxt ends the file with a newline; only that last line may be empty.
      if (values == vertex_count) return;
      r.fail("empty line: a mask holds one 0 or 1 per vertex");
    }
    if (r.size() != 1 || (r.text(0) != "0" && r.text(0) != "1")) r.fail("expected 0 or 1");
    if (values == vertex_count) r.fail("more lines than the mesh's " + std::to_string(vertex_count) + " vertices");
    if (r.text(0) == "1") selected.push_back(values);
    ++values;
  });
  if (values != vertex_count) {
    TextRecord(file, values, "").fail("mask has " + std::to_string(values) + " values for the mesh's " +
                                      std::to_string(vertex_count) + " vertices");
  }
  return selected;
}

std::vector<BoxPrediction> read_mmdet3d_boxes(const nlohmann::json& document) {
  const Reader root(document);
  root.expect_object();
  const Reader labels = root.field("labels_3d"), scores = root.field("scores_3d"), boxes = root.field("bboxes_3d");
  if (root.has("box_type_3d")) {
    const std::string type = root.field("box_type_3d").string();
    if (type != "Depth" && type != "LiDAR") {
      root.field("box_type_3d").fail("box type '" + type + "' is not read (Depth or LiDAR: z up)");
    }
  }
  const size_t count = boxes.size();
  if (labels.size() != count || scores.size() != count) {
    root.fail("labels_3d, scores_3d and bboxes_3d must be equally long (" + std::to_string(labels.size()) + ", " +
              std::to_string(scores.size()) + ", " + std::to_string(count) + ")");
  }
  std::vector<BoxPrediction> out;
  out.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const Reader row = boxes.at(i);
    // 7 numbers; models that predict velocity append two more (box_dim 9).
    if (row.size() != 7 && row.size() != 9) row.fail("a box is 7 numbers (x, y, z, dx, dy, dz, yaw), got " + std::to_string(row.size()));
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = row.at(k).number();
    for (int k = 3; k < 6; ++k) {
      if (!(v[k] > 0)) row.at(k).fail("box size must be positive");
    }
    BoxPrediction p;
    p.label_id = labels.at(i).integer(0);
    p.score = scores.at(i).number_in(0, 1);
    p.box.center = Vec3(v[0], v[1], v[2] + 0.5 * v[5]);  // bottom centre to gravity centre
    p.box.extents = Vec3(v[3], v[4], v[5]);
    p.box.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(v[6], Vec3::UnitZ()));
    out.push_back(p);
  }
  return out;
}

}  // namespace graft::scene
