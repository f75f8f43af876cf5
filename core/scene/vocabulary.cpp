#include <algorithm>
#include <cctype>
#include <sstream>

#include "scene/scene.h"

namespace graft::scene {
namespace {

// Irregular plurals that the suffix rules below would get wrong.
const std::map<std::string, std::string>& irregular_plurals() {
  static const std::map<std::string, std::string> table = {
      {"shelves", "shelf"}, {"knives", "knife"}, {"people", "person"}, {"mice", "mouse"},
      {"leaves", "leaf"},   {"feet", "foot"},    {"children", "child"}, {"cacti", "cactus"},
  };
  return table;
}

// Words ending in "s" that are singular; folding them would break matching.
bool keeps_trailing_s(const std::string& word) {
  static const std::vector<std::string> singular = {"glass", "bus", "gas", "lens", "series",
                                                    "chassis", "bias", "canvas", "cactus",
                                                    "dress", "mattress", "press", "status"};
  if (std::find(singular.begin(), singular.end(), word) != singular.end()) return true;
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return word.size() > s.size() && word.compare(word.size() - s.size(), s.size(), s) == 0;
  };
  return ends("ss") || ends("us") || ends("is") || word.size() <= 3;
}

std::string singular(const std::string& word) {
  auto it = irregular_plurals().find(word);
  if (it != irregular_plurals().end()) return it->second;
  if (keeps_trailing_s(word) || word.back() != 's') return word;
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return word.size() > s.size() + 1 && word.compare(word.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("ies")) return word.substr(0, word.size() - 3) + "y";
  if (ends("ches") || ends("shes") || ends("xes") || ends("sses") || ends("zes"))
    return word.substr(0, word.size() - 2);
  return word.substr(0, word.size() - 1);
}

}  // namespace

std::string ClassVocabulary::fold_spelling(const std::string& name) {
  std::string lowered;
  lowered.reserve(name.size());
  for (unsigned char c : name) {
    if (c == '_' || c == '-' || std::isspace(c)) {
      lowered.push_back(' ');
    } else {
      lowered.push_back(static_cast<char>(std::tolower(c)));
    }
  }
  std::istringstream words(lowered);
  std::string word, folded;
  while (words >> word) {
    if (!folded.empty()) folded.push_back(' ');
    folded += singular(word);
  }
  return folded;
}

ClassVocabulary::ClassVocabulary(const std::map<std::string, std::string>& synonyms) {
  for (const auto& [alias, canonical] : synonyms) {
    synonyms_[fold_spelling(alias)] = fold_spelling(canonical);
  }
}

ClassVocabulary ClassVocabulary::with_default_synonyms() {
  // Aliases from auditing every label of the VSI-Bench meta (ScanNet, ScanNet++,
  // ARKitScenes) against how people name those objects. Only true synonyms: a
  // scene holding both spellings keeps them apart (Scene::resolve_class_keys matches the
  // exact spelling first), and near-kin labels stay apart (heater/radiator,
  // stove/oven, cushion/pillow, desk/table). config/graft.json holds the same table.
  return ClassVocabulary({
      // Common spellings and everyday names.
      {"television", "tv"},
      {"trash can", "trash bin"},
      {"garbage bin", "trash bin"},
      {"garbage can", "trash bin"},
      {"wastebasket", "trash bin"},
      {"waste bin", "trash bin"},
      {"fridge", "refrigerator"},
      {"couch", "sofa"},
      {"night stand", "nightstand"},
      {"bedside table", "nightstand"},
      {"bath tub", "bathtub"},
      {"washbasin", "sink"},
      // ScanNet++ labels, multi-word ones especially, as questions name them.
      {"coat rack", "coat hanger"},
      {"coat stand", "coat hanger"},
      {"ceiling lamp", "ceiling light"},
      {"overhead light", "ceiling light"},
      {"mouse", "computer mouse"},
      {"computer case", "computer tower"},
      {"pc tower", "computer tower"},
      {"desktop computer", "computer tower"},
      {"chopping board", "cutting board"},
      {"extractor fan", "exhaust fan"},
      {"ventilation fan", "exhaust fan"},
      {"power bar", "power strip"},
      {"surge protector", "power strip"},
      {"extension strip", "power strip"},
      {"shoe shelf", "shoe rack"},
      {"shoe stand", "shoe rack"},
      {"desk lamp", "table lamp"},
      {"white board", "whiteboard"},
      {"dry erase board", "whiteboard"},
      {"headset", "headphones"},
      {"laptop computer", "laptop"},
      {"luggage", "suitcase"},
      {"mug", "cup"},
      {"pail", "bucket"},
      // ScanNet labels.
      {"bookcase", "bookshelf"},
      {"book shelf", "bookshelf"},
      {"wardrobe", "closet"},
      {"night table", "nightstand"},
      {"countertop", "counter"},
      {"counter top", "counter"},
      {"washer", "washing machine"},
      {"laundry machine", "washing machine"},
      {"phone", "telephone"},
      {"microwave oven", "microwave"},
      {"rucksack", "backpack"},
      {"houseplant", "plant"},
      {"armchair", "chair"},
      {"rubbish bin", "trash bin"},
      {"dustbin", "trash bin"},
      // ARKitScenes labels. "toilet bowl" and "microwave oven" must not fall to the suffix
  // rule's "bowl" and "oven", which are classes of their own.
      {"dish washer", "dishwasher"},
      {"cooktop", "stove"},
      {"stovetop", "stove"},
      {"cooker", "stove"},
      {"footstool", "stool"},
      {"tub", "bathtub"},
      {"toilet bowl", "toilet"},
      {"settee", "sofa"},
      {"loveseat", "sofa"},
      {"love seat", "sofa"},
      {"fire place", "fireplace"},
      // Detector class names (UniDet3D's ARKitScenes and MultiScan lists).
      {"tv monitor", "tv"},
  });
}

std::string ClassVocabulary::fold(const std::string& name) const {
  const std::string folded = fold_spelling(name);
  auto it = synonyms_.find(folded);
  return it == synonyms_.end() ? folded : it->second;
}

}  // namespace graft::scene
