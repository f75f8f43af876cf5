// The rules backbone answers only what the geometry determines: hand-built
// scenes where a role is absent, ambiguous, or headed by an estimated normal
// get needs_model with the role and the cause; the same questions made
// determinate (a given normal, a qualifier that picks the instance) are answered.
#include <gtest/gtest.h>

#include "answer/answer.h"
#include "wire/wire.h"

namespace {

using graft::answer::AnswerRequest;
using graft::answer::Orchestrator;
using graft::scene::ObjectNode;
using graft::scene::Scene;
using graft::scene::SceneBuilder;

ObjectNode object(const std::string& id, const std::string& label, double x, double y,
                  const graft::geometry::Vec3& extents = {1.0, 1.0, 1.0}) {
  ObjectNode o;
  o.id = id;
  o.label = label;
  o.room_id = "room_0";
  o.box.center = {x, y, 0.5};
  o.box.extents = extents;
  return o;
}

// Plan view, metres: the sofa at the origin with outward normal -y (so facing
// the sofa from it looks +y), the tv ahead at (0, 5), the bed up-left at (-4, 4), two tables either
// side of the sofa, and a lamp touching the right-hand table only.
Scene room(bool sofa_normal_given) {
  SceneBuilder s;
  s.id() = "determinacy";
  s.rooms().push_back({"room_0", "living room", "", {}, {}, std::nullopt});
  ObjectNode sofa = object("sofa_0", "sofa", 0, 0, {2.0, 1.0, 0.8});
  sofa.normal = {0, -1, 0};
  sofa.normal_given = sofa_normal_given;
  s.objects() = {sofa,
               object("tv_0", "tv", 0, 5, {1.0, 0.1, 0.6}),
               object("bed_0", "bed", -4, 4, {2.0, 1.6, 0.5}),
               object("table_right", "table", 3, 0, {1.2, 0.8, 0.7}),
               object("table_left", "table", -3, 0, {0.6, 0.6, 0.5}),
               object("lamp_0", "lamp", 3.8, 0, {0.3, 0.3, 1.5})};
  s.vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>(
      graft::scene::ClassVocabulary::with_default_synonyms());
  return s.build();
}

const std::vector<std::string> kTwoTurns = {"A. Turn Left, Turn Right", "B. Turn Right, Turn Left",
                                            "C. Turn Back, Turn Left"};

std::string route(const std::string& header, const std::string& first, const std::string& second) {
  return "You are a robot " + header + ". You want to navigate to the " + second +
         ". You will perform the following actions (Note: for each [please fill in], choose either "
         "'turn back,' 'turn left,' or 'turn right.'): 1. [please fill in] 2. Go forward until the " + first +
         ". 3. [please fill in] 4. Go forward until the " + second + ". You have reached the final destination.";
}

class RulesDeterminacy : public ::testing::Test {
 protected:
  // The reply, as /v1/answer sends it (without the scene id).
  nlohmann::json ask(const Scene& scene, const std::string& question, std::vector<std::string> options = {}) {
    AnswerRequest request;
    request.question = question;
    request.options = std::move(options);
    return graft::wire::to_json(scene, rules_.answer(scene, request), true);
  }
  // needs_model, no answer, and a reason naming each of `words`.
  static void expect_needs_model(const nlohmann::json& r, std::initializer_list<const char*> words) {
    EXPECT_TRUE(r["needs_model"].get<bool>()) << r["answer"].dump() << " " << r["answer_text"];
    EXPECT_TRUE(r["answer"].is_null());
    const std::string reason = r.at("needs_model_reason");
    for (const char* word : words) {
      EXPECT_NE(reason.find(word), std::string::npos) << reason << " lacks " << word;
    }
  }

  Orchestrator rules_{{}, nullptr, nullptr};
  Scene estimated_ = room(false), given_ = room(true);
};

TEST_F(RulesDeterminacy, AnAbsentStartNeedsAModel) {
  const auto r = ask(given_, route("beginning at the door and facing the tv", "bed", "tv"), kTwoTurns);
  expect_needs_model(r, {"start", "'the door'", "not in the scene graph"});
  // The model still gets the BEV, the absent start drawn and flagged as estimated.
  EXPECT_EQ(r["module"], "bev");
  EXPECT_TRUE(r["evidence"]["result"]["marks"][0]["estimated"].get<bool>());
}

TEST_F(RulesDeterminacy, AnAbsentFacingObjectNeedsAModel) {
  const auto r = ask(given_, route("beginning at the sofa and facing into the room", "bed", "tv"), kTwoTurns);
  expect_needs_model(r, {"facing", "into the room"});
}

TEST_F(RulesDeterminacy, FacingTheStartObjectNeedsAGivenNormal) {
  const std::string question = route("beginning at the sofa and facing the sofa", "bed", "tv");
  expect_needs_model(ask(estimated_, question, kTwoTurns), {"heading", "normal", "estimated"});

  // Given: facing the sofa looks +y; the bed is ahead-left (+45 deg), then the
  // tv lies to the right of the bed-ward leg.
  const auto r = ask(given_, question, kTwoTurns);
  EXPECT_FALSE(r["needs_model"].get<bool>()) << r["needs_model_reason"];
  EXPECT_EQ(r["answer"], "A");
  EXPECT_EQ(r["evidence"]["result"]["heading_source"], "start_normal");
}

TEST_F(RulesDeterminacy, TwoInstancesOfAClassNeedAQualifier) {
  const std::string header = "beginning at the sofa and facing the tv";
  expect_needs_model(ask(given_, route(header, "coffee table", "tv"), kTwoTurns),
                     {"landmark", "'the coffee table'", "2 instances", "table_left", "table_right"});

  // The lamp touches only the right-hand table: turn right to it, then left to the tv.
  const auto picked = ask(given_, route(header, "table next to the lamp", "tv"), kTwoTurns);
  EXPECT_FALSE(picked["needs_model"].get<bool>()) << picked["needs_model_reason"];
  EXPECT_EQ(picked["answer"], "B");
  EXPECT_EQ(picked["evidence"]["call"]["arguments"]["waypoints"][0], "table_right");

  const auto farthest = ask(given_, route(header, "table farthest from the lamp", "tv"), kTwoTurns);
  EXPECT_FALSE(farthest["needs_model"].get<bool>()) << farthest["needs_model_reason"];
  EXPECT_EQ(farthest["evidence"]["call"]["arguments"]["waypoints"][0], "table_left");
  // The left-hand table: turn left to it, then right to the tv.
  EXPECT_EQ(farthest["answer"], "A");
}

TEST_F(RulesDeterminacy, AFullyDeterminedRouteIsAnswered) {
  // Estimated normals do not matter when the heading runs from the sofa to the tv.
  const auto r = ask(estimated_, route("beginning at the sofa and facing the tv", "bed", "lamp"),
                     {"A. Turn Left, Turn Back", "B. Turn Left, Turn Right", "C. Turn Right, Turn Right"});
  EXPECT_FALSE(r["needs_model"].get<bool>()) << r["needs_model_reason"];
  EXPECT_EQ(r["evidence"]["result"]["heading_source"], "start_to_facing");
  // To the bed (-4, 4): left of +y; from there the lamp (3.8, 0) is behind-right (-150 deg): back.
  EXPECT_EQ(r["answer"], "A");
}

TEST_F(RulesDeterminacy, EveryFamilyHoldsBackOnAnAmbiguousInstance) {
  const std::string size = "What is the length of the longest dimension (length, width, or height) of the ";
  expect_needs_model(ask(given_, size + "table, measured in centimeters?"), {"target", "2 instances"});
  const auto picked = ask(given_, size + "table next to the lamp, measured in centimeters?");
  EXPECT_FALSE(picked["needs_model"].get<bool>()) << picked["needs_model_reason"];
  EXPECT_NEAR(picked["answer"].get<double>(), 120.0, 1e-9);

  // The BEV cannot stand at one of two tables: a reason, not a 400.
  expect_needs_model(ask(given_, "If I am standing by the sofa and facing the table, is the bed to my left or right?",
                         {"A. left", "B. right"}),
                     {"facing", "2 instances"});
  expect_needs_model(ask(given_, "Measuring from the closest point of each object, what is the distance between "
                                 "the sofa and the table (in meters)?"),
                     {"second object", "2 instances"});
  // A colour the graph does not hold picks nothing.
  expect_needs_model(ask(given_, size + "white table, measured in centimeters?"), {"2 instances"});
  // Counting is over the class, so two tables are simply counted.
  const auto count = ask(given_, "How many table(s) are in this room?");
  EXPECT_FALSE(count["needs_model"].get<bool>());
  EXPECT_EQ(count["answer"], 2);
  expect_needs_model(ask(given_, "How many piano(s) are in this room?"), {"target", "'piano(s)'", "not in the scene graph"});
}

}  // namespace
