// Every real VSI-Bench question in the shared data must parse to its
// question_type with roles resolved against its scene (skipped when absent,
// failed under CI=true: see shared_data.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

#include "query/query.h"
#include "shared_data.h"
#include "wire/wire.h"

namespace fs = std::filesystem;
using namespace graft;
using namespace graft::query;

namespace {

const fs::path kVsiDir = graft::testing::vsibench_dir();

struct RealQuestion {
  std::string scene_id;
  nlohmann::json json;
};

struct RealData {
  std::map<std::string, scene::Scene> scenes;  // all 288 VSI-Bench scenes, indexed
  std::vector<RealQuestion> questions;
};

const RealData& real_data() {
  static const RealData data = [] {
    RealData loaded;
    for (const auto& entry : fs::directory_iterator(kVsiDir / "questions")) {
      std::ifstream in(entry.path());
      const auto file = nlohmann::json::parse(in);
      for (const auto& question : file.at("questions")) {
        loaded.questions.push_back({question.at("scene_name").get<std::string>(), question});
      }
    }
    const auto vocabulary = std::make_shared<const scene::ClassVocabulary>(
        scene::ClassVocabulary::with_default_synonyms());
    for (const auto& entry : fs::directory_iterator(kVsiDir / "meta")) {
      for (auto& parsed : scene::load_scene_file(entry.path())) {
        parsed = graft::scene::with_vocabulary(parsed, vocabulary);
        loaded.scenes.emplace(parsed.id(), std::move(parsed));
      }
    }
    return loaded;
  }();
  return data;
}

#define SKIP_WITHOUT_SHARED_DATA() GRAFT_REQUIRE_VSIBENCH()

std::vector<std::string> options_of(const nlohmann::json& question) {
  return question.contains("options") ? question["options"].get<std::vector<std::string>>()
                                      : std::vector<std::string>{};
}

ParsedQuestion parse_real(const RealQuestion& question) {
  return parse_question(question.json.at("question").get<std::string>(), options_of(question.json),
                        real_data().scenes.at(question.scene_id));
}

const RouteRoles& route_of(const std::string& scene_id, const std::string& goal_words) {
  static std::map<std::string, ParsedQuestion> parsed;
  for (const auto& question : real_data().questions) {
    if (question.scene_id != scene_id || question.json["question_type"] != "route_planning") continue;
    const std::string text = question.json["question"];
    if (text.find(goal_words) == std::string::npos) continue;
    return *parsed.emplace(scene_id + goal_words, parse_real(question)).first->second.route;
  }
  throw std::runtime_error("no route question in " + scene_id + " mentioning '" + goal_words + "'");
}

std::vector<std::string> category_keys(const std::vector<Mention>& mentions) {
  std::vector<std::string> keys;
  for (const auto& mention : mentions) keys.push_back(mention.class_name);
  return keys;
}

}  // namespace

// The headline check: family == question_type for all, every role resolved for
// every family but route planning (whose landmarks may be estimated), and the
// share parsed per family printed for the report.
TEST(RealQuestions, EveryQuestionParsesToItsFamilyWithResolvedRoles) {
  SKIP_WITHOUT_SHARED_DATA();
  const auto& data = real_data();
  ASSERT_GT(data.questions.size(), 250u);
  std::map<std::string, std::pair<int, int>> share;  // family -> (parsed fully, total)
  int route_mentions = 0, route_resolved = 0;
  for (const auto& question : data.questions) {
    const std::string family = question.json.at("question_type");
    auto& [ok, total] = share[family];
    ++total;
    ParsedQuestion parsed;
    try {
      parsed = parse_real(question);
    } catch (const Error& error) {
      ADD_FAILURE() << question.json["question"] << " -> " << error.what();
      continue;
    }
    bool fine = family_name(parsed.family) == family;
    EXPECT_EQ(family_name(parsed.family), family) << question.json["question"];
    EXPECT_EQ(parsed.options.size(), options_of(question.json).size());
    if (parsed.family == Family::RoutePlanning) {
      for (const Mention* mention : parsed.mentions()) {
        ++route_mentions;
        route_resolved += mention->resolved();
      }
    } else {
      for (const Mention* mention : parsed.mentions()) {
        const bool resolved = mention->resolved() || !mention->room_id.empty();
        EXPECT_TRUE(resolved) << question.json["question"] << ": '" << mention->phrase << "'";
        fine = fine && resolved;
      }
      for (const auto& option : parsed.options) {
        for (const auto& object : option.objects) {
          EXPECT_TRUE(object.resolved()) << question.json["question"] << ": option '" << option.text << "'";
          fine = fine && object.resolved();
        }
      }
    }
    ok += fine;
  }
  std::cout << "share parsed per family (family matches, every role resolved):\n";
  for (const auto& [family, counts] : share) {
    std::cout << "  " << std::left << std::setw(30) << family << counts.first << "/" << counts.second << "\n";
    EXPECT_EQ(counts.first, counts.second) << family;
  }
  std::cout << "  route landmarks (start, facing, steps, goal) resolved to scene classes: " << route_resolved
            << "/" << route_mentions << " (the rest are estimated downstream)\n";
  EXPECT_EQ(share.size(), 10u);
}

// Each family's roles carry the right objects, checked against the ground
// truth where the roles alone decide it.
TEST(RealQuestions, RolesMatchTheTemplatesAndTheGroundTruthOptions) {
  SKIP_WITHOUT_SHARED_DATA();
  for (const auto& question : real_data().questions) {
    const ParsedQuestion parsed = parse_real(question);
    const std::string text = question.json["question"];
    const std::string truth = question.json["ground_truth"].is_string()
                                  ? question.json["ground_truth"].get<std::string>()
                                  : question.json["ground_truth"].dump();
    switch (parsed.family) {
      case Family::ObjectCounting:
      case Family::ObjectSizeEstimation:
        ASSERT_TRUE(parsed.target) << text;
        EXPECT_NE(text.find(parsed.target->class_name), std::string::npos) << text;
        break;
      case Family::ObjectAbsDistance:
        ASSERT_EQ(parsed.pair.size(), 2u) << text;
        EXPECT_LT(text.find("the " + parsed.pair[0].class_name + " and"), text.find(" and the " + parsed.pair[1].class_name))
            << text;
        break;
      case Family::RoomSizeEstimation:
        EXPECT_TRUE(parsed.mentions().empty()) << text;
        break;
      case Family::ObjectRelDistance: {
        ASSERT_TRUE(parsed.anchor) << text;
        EXPECT_EQ(parsed.extremum, text.find("farthest") == std::string::npos ? Extremum::Closest : Extremum::Farthest);
        ASSERT_EQ(parsed.candidates.size(), parsed.options.size()) << text;
        for (size_t i = 0; i < parsed.options.size(); ++i) {
          EXPECT_EQ(parsed.options[i].objects.at(0).class_keys, parsed.candidates[i].class_keys) << text;
        }
        break;
      }
      case Family::ObjectRelDirectionHard:
      case Family::ObjectRelDirectionMedium:
      case Family::ObjectRelDirectionEasy:
        ASSERT_TRUE(parsed.standing && parsed.facing && parsed.target) << text;
        EXPECT_NE(text.find("standing by the " + parsed.standing->class_name), std::string::npos) << text;
        EXPECT_NE(text.find("facing the " + parsed.facing->class_name), std::string::npos) << text;
        EXPECT_NE(text.find("is the " + parsed.target->class_name + " to"), std::string::npos) << text;
        for (const auto& option : parsed.options) EXPECT_FALSE(option.direction.empty()) << option.text;
        break;
      case Family::ObjAppearanceOrder: {
        // The true option orders exactly the question's categories.
        ASSERT_EQ(parsed.categories.size(), 4u) << text;
        auto asked = category_keys(parsed.categories);
        const auto& right = *std::find_if(parsed.options.begin(), parsed.options.end(),
                                          [&](const Option& o) { return std::string(1, o.letter) == truth; });
        auto ordered = category_keys(right.objects);
        std::sort(asked.begin(), asked.end());
        std::sort(ordered.begin(), ordered.end());
        EXPECT_EQ(asked, ordered) << text;
        break;
      }
      case Family::RoutePlanning:
        ASSERT_TRUE(parsed.route) << text;
        EXPECT_GE(parsed.route->turns_to_fill, 2) << text;
        for (const auto& option : parsed.options) {
          EXPECT_EQ(static_cast<int>(option.turns.size()), parsed.route->turns_to_fill) << option.text;
        }
        break;
      default:
        ADD_FAILURE() << "unexpected family for " << text;
    }
  }
}

// The four human-written route questions, role by role.
TEST(RealQuestions, RouteToiletToRefrigeratorFacesTheStartItself) {
  SKIP_WITHOUT_SHARED_DATA();
  const RouteRoles& route = route_of("scene0207_02", "toilet");
  EXPECT_EQ(route.start.head, "toilet");
  EXPECT_FALSE(route.start.resolved());  // no toilet in this scene's boxes: estimated downstream
  EXPECT_EQ(route.facing_mode, FacingMode::Toward);
  EXPECT_TRUE(route.facing_is_start);
  EXPECT_EQ(route.goal.class_name, "refrigerator");
  ASSERT_EQ(route.steps.size(), 6u);
  EXPECT_EQ(route.steps[0].kind, RouteStep::Kind::FillTurn);
  EXPECT_EQ(route.steps[1].landmark.phrase, "the bathroom sink");
  EXPECT_EQ(route.steps[3].landmark.phrase, "the kitchen counter");
  EXPECT_EQ(route.steps[3].landmark.class_name, "counter");  // "kitchen counter" -> scene class "counter"
  EXPECT_EQ(route.steps[3].landmark.match, MatchRule::Suffix);
  EXPECT_EQ(route.steps[5].landmark.class_name, "refrigerator");
  EXPECT_EQ(route.turns_to_fill, 3);
}

TEST(RealQuestions, RouteWithYourBackToTheFridgeHeadsAwayFromIt) {
  SKIP_WITHOUT_SHARED_DATA();
  const RouteRoles& route = route_of("scene0231_00", "fridge");
  EXPECT_EQ(route.start.class_name, "refrigerator");
  EXPECT_EQ(route.facing.phrase, "the fridge");
  EXPECT_EQ(route.facing.class_name, "refrigerator");
  EXPECT_EQ(route.facing.match, MatchRule::Synonym);
  EXPECT_EQ(route.facing_mode, FacingMode::BackTo);
  EXPECT_TRUE(route.facing_is_start);
  // The goal keeps its qualifier: trophies ON the open shelving.
  EXPECT_EQ(route.goal.head, "trophies");
  EXPECT_EQ(route.goal.relation, "on");
  ASSERT_TRUE(route.goal.reference);
  EXPECT_EQ(route.goal.reference->head, "open shelving");
  ASSERT_EQ(route.steps.size(), 7u);
  EXPECT_EQ(route.steps[0].landmark.phrase, "the kitchen island");
  EXPECT_EQ(route.steps[2].landmark.class_name, "chair");  // "the chairs"
  EXPECT_EQ(route.steps[4].landmark.head, "column");
  EXPECT_TRUE(route.steps[4].past);  // "Go forward until past the column"
  EXPECT_FALSE(route.steps[2].past);
  EXPECT_EQ(route.turns_to_fill, 3);
}

TEST(RealQuestions, RouteFacingTheWallBehindTheSofaUsesTheSofaNormal) {
  SKIP_WITHOUT_SHARED_DATA();
  const RouteRoles& route = route_of("scene0593_00", "printer");
  EXPECT_EQ(route.start.class_name, "sofa");
  EXPECT_EQ(route.facing.head, "wall");
  EXPECT_EQ(route.facing.relation, "behind");
  ASSERT_TRUE(route.facing.reference);
  EXPECT_EQ(route.facing.reference->class_name, "sofa");
  EXPECT_EQ(route.facing_mode, FacingMode::Toward);
  EXPECT_TRUE(route.facing_is_start);
  EXPECT_EQ(route.steps[1].landmark.class_name, "trash bin");  // "paper disposal bin", by head noun
  EXPECT_EQ(route.steps[1].landmark.match, MatchRule::HeadNoun);
  EXPECT_EQ(route.steps[3].landmark.class_name, "fan");  // "electric fan"
  EXPECT_EQ(route.goal.class_name, "printer");
}

TEST(RealQuestions, RouteFromTheDollhouseKeepsNearbyAndOnTopQualifiers) {
  SKIP_WITHOUT_SHARED_DATA();
  const RouteRoles& route = route_of("scene0697_01", "dollhouse");
  EXPECT_EQ(route.start.head, "dollhouse");
  EXPECT_FALSE(route.start.resolved());
  EXPECT_EQ(route.start.relation, "near");
  ASSERT_TRUE(route.start.reference);
  EXPECT_EQ(route.start.reference->class_name, "window");
  EXPECT_EQ(route.facing.class_name, "window");
  EXPECT_EQ(route.facing_mode, FacingMode::Toward);
  EXPECT_FALSE(route.facing_is_start);
  ASSERT_EQ(route.steps.size(), 4u);
  const Mention& cabinet = route.steps[1].landmark;
  EXPECT_EQ(cabinet.head, "cabinet");
  EXPECT_EQ(cabinet.relation, "under");  // "with a mirror on top of that"
  ASSERT_TRUE(cabinet.reference);
  EXPECT_EQ(cabinet.reference->class_name, "mirror");
  EXPECT_EQ(route.goal.head, "hanging picture");
  EXPECT_EQ(route.turns_to_fill, 2);
}

// The benchmark's templates filled with every class of every one of the 288
// scenes (labels such as "trash can", "tv", "shoes", "kitchen cabinet") must
// resolve exactly to that class: the questions the shared files do not hold.
TEST(RealQuestions, TemplatesResolveEveryClassOfEveryScene) {
  SKIP_WITHOUT_SHARED_DATA();
  size_t checked = 0;
  for (const auto& [id, scene] : real_data().scenes) {
    std::vector<std::string> labels;
    for (const auto& [key, positions] : scene.class_index()) labels.push_back(scene.objects()[positions[0]].label);
    std::vector<std::string> questions;
    for (const auto& label : labels) {
      questions.push_back("How many " + label + "(s) are in this room?");
      questions.push_back("What is the length of the longest dimension (length, width, or height) of the " + label +
                          ", measured in centimeters?");
      questions.push_back("If I am standing by the " + label + " and facing the " + label + ", is the " + label +
                          " to the left or the right of the " + label + "?");
    }
    for (size_t i = 0; i + 3 < labels.size(); ++i) {
      const std::string list = labels[i] + ", " + labels[i + 1] + ", " + labels[i + 2];
      questions.push_back("Measuring from the closest point of each object, which of these objects (" + list +
                          ") is the closest to the " + labels[i + 3] + "?");
      questions.push_back("What will be the first-time appearance order of the following categories in the video: " +
                          list + ", " + labels[i + 3] + "?");
      questions.push_back("Measuring from the closest point of each object, what is the distance between the " +
                          labels[i] + " and the " + labels[i + 3] + " (in meters)?");
    }
    for (const auto& question : questions) {
      const ParsedQuestion parsed = parse_question(question, {}, scene);
      ASSERT_FALSE(parsed.mentions().empty()) << question;
      for (const Mention* mention : parsed.mentions()) {
        EXPECT_EQ(mention->match, MatchRule::Exact) << id << ": " << question << " -> " << wire::to_json(*mention).dump();
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000u);
}

namespace {

// A question counting `name` in a real scene that holds `label`: the class it resolves to.
std::vector<std::string> counted_keys(const std::string& name, const std::string& label) {
  const std::string key = scene::ClassVocabulary::fold_spelling(label);
  for (const auto& [id, s] : real_data().scenes) {
    if (!s.class_index().count(key)) continue;
    const auto parsed = parse_question("How many " + name + "(s) are in this room?", {}, s);
    return parsed.target ? parsed.target->class_keys : std::vector<std::string>{};
  }
  ADD_FAILURE() << "no shared scene holds '" << label << "'";
  return {};
}

}  // namespace

// Every label of the three source datasets, asked by its own name, is that
// class and nothing else: no synonym swallows a label that sits beside it.
TEST(VocabularyAudit, EveryMetaLabelNamesItself) {
  SKIP_WITHOUT_SHARED_DATA();
  int labels = 0;
  for (const auto& [id, s] : real_data().scenes) {
    for (const auto& [key, positions] : s.class_index()) {
      const auto parsed = parse_question("How many " + key + "(s) are in this room?", {}, s);
      ASSERT_TRUE(parsed.target.has_value()) << id << " " << key;
      EXPECT_EQ(parsed.target->class_keys, std::vector<std::string>{key}) << id << ": " << key;
      ++labels;
    }
  }
  EXPECT_GT(labels, 1000);
}

// How questions name the labels, multi-word ScanNet++ ones especially.
TEST(VocabularyAudit, QuestionWordingsReachTheLabels) {
  SKIP_WITHOUT_SHARED_DATA();
  const std::vector<std::pair<const char*, const char*>> wordings = {
      {"coat rack", "coat hanger"},     {"ceiling lamp", "ceiling light"}, {"mouse", "computer mouse"},
      {"pc tower", "computer tower"},   {"chopping board", "cutting board"}, {"extractor fan", "exhaust fan"},
      {"power bar", "power strip"},     {"shoe shelf", "shoe rack"},       {"desk lamp", "table lamp"},
      {"white board", "whiteboard"},    {"headset", "headphones"},         {"luggage", "suitcase"},
      {"mug", "cup"},                   {"bookcase", "bookshelf"},         {"wardrobe", "closet"},
      {"countertop", "counter"},        {"washer", "washing machine"},     {"washing machine", "washer"},
      {"microwave oven", "microwave"},  {"phone", "telephone"},            {"trash can", "trash bin"},
      {"trash bin", "trash can"},       {"dish washer", "dishwasher"},     {"cooktop", "stove"},
      {"toilet bowl", "toilet"},        {"loveseat", "sofa"},              {"fire place", "fireplace"},
  };
  for (const auto& [name, label] : wordings) {
    EXPECT_EQ(counted_keys(name, label), std::vector<std::string>{scene::ClassVocabulary::fold_spelling(label)})
        << "'" << name << "' should name '" << label << "'";
  }
}
