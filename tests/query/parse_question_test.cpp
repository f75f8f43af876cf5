// Hand-written questions over a small two-room scene: ScanQA-style open
// questions, paraphrases of every family, class resolution rules, options,
// and what each bad input gets.
#include <gtest/gtest.h>

#include "query/query.h"
#include "wire/wire.h"

using namespace graft;
using namespace graft::query;

namespace {

scene::Scene make_scene() {
  scene::SceneBuilder scene;
  scene.id() = "flat";
  scene.rooms().push_back({"kitchen_1", "kitchen", "", {}, {}, std::nullopt});
  scene.rooms().push_back({"living_1", "living room", "", {}, {}, std::nullopt});
  int next = 0;
  for (const char* label : {"chair", "chair", "sofa", "tv", "trash can", "coffee table", "side table",
                            "refrigerator", "lamp", "counter", "sink", "bed", "Kitchen_Cabinets"}) {
    scene::ObjectNode object;
    object.id = "o" + std::to_string(next++);
    object.label = label;
    object.room_id = next < 3 ? "kitchen_1" : "living_1";
    scene.objects().push_back(object);
  }
  scene.vocabulary() = std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  return scene.build();
}

const scene::Scene& flat() {
  static const scene::Scene scene = make_scene();
  return scene;
}

ParsedQuestion parse(const std::string& question, const std::vector<std::string>& options = {}) {
  return parse_question(question, options, flat());
}

// The kind and message of the Error a call throws (fails the test if none).
template <typename Call>
std::pair<ErrorKind, std::string> error_of(Call call) {
  try {
    call();
  } catch (const Error& error) {
    return {error.kind(), error.what()};
  }
  ADD_FAILURE() << "no graft::Error thrown";
  return {ErrorKind::Internal, ""};
}

}  // namespace

// ---- ScanQA-style open questions ----

TEST(VisualAttribute, ColorOfTheChairInTheKitchen) {
  const auto parsed = parse("What color is the chair in the kitchen?");
  EXPECT_EQ(parsed.family, Family::VisualAttribute);
  EXPECT_EQ(parsed.attribute, "color");
  ASSERT_TRUE(parsed.target);
  EXPECT_EQ(parsed.target->class_name, "chair");
  EXPECT_EQ(parsed.target->phrase, "the chair in the kitchen");
  EXPECT_EQ(parsed.target->relation, "in");
  ASSERT_TRUE(parsed.target->reference);
  EXPECT_EQ(parsed.target->reference->room_id, "kitchen_1");
  EXPECT_EQ(parsed.target->reference->match, MatchRule::Room);
}

TEST(VisualAttribute, OtherAttributesAndWordings) {
  EXPECT_EQ(parse("What is the material of the sofa?").attribute, "material");
  EXPECT_EQ(parse("What colour are the chairs?").attribute, "color");
  EXPECT_EQ(parse("What colour are the chairs?").target->class_name, "chair");
  const auto looks = parse("What does the lamp look like?");
  EXPECT_EQ(looks.family, Family::VisualAttribute);
  EXPECT_EQ(looks.attribute, "appearance");
  EXPECT_EQ(looks.target->class_name, "lamp");
  EXPECT_EQ(parse("what is the bed made of").attribute, "material");
  EXPECT_EQ(parse("What shape is the coffee table?").target->class_name, "coffee table");
  const auto left_of = parse("What color table is on the left side of the kitchen cabinets?");
  EXPECT_EQ(left_of.family, Family::VisualAttribute);
  EXPECT_EQ(left_of.target->head, "table");
  EXPECT_FALSE(left_of.target->resolved());  // only "coffee table" and "side table" here
  EXPECT_EQ(left_of.target->relation, "left_of");
  EXPECT_EQ(left_of.target->reference->class_name, "kitchen cabinet");
  // A qualifier inside the phrase, and one that is no relation at all.
  EXPECT_EQ(parse("What color is the lamp next to the sofa?").target->reference->class_name, "sofa");
  EXPECT_EQ(parse("What color sofa is it?").target->class_name, "sofa");
}

TEST(ObjectLocation, WhereIsAndWhereCanIFind) {
  const auto lamp = parse("Where is the lamp?");
  EXPECT_EQ(lamp.family, Family::ObjectLocation);
  EXPECT_EQ(lamp.target->class_name, "lamp");
  EXPECT_EQ(parse("Where are the chairs located?").target->class_name, "chair");
  const auto fridge = parse("Where can I find the fridge?");
  EXPECT_EQ(fridge.family, Family::ObjectLocation);
  EXPECT_EQ(fridge.target->class_name, "refrigerator");
  EXPECT_EQ(fridge.target->match, MatchRule::Synonym);
  EXPECT_EQ(parse("In which room is the sofa?").target->class_name, "sofa");
}

// ---- paraphrases of the VSI-Bench families ----

TEST(Paraphrases, Counting) {
  const auto there = parse("How many chairs are there?");
  EXPECT_EQ(there.family, Family::ObjectCounting);
  EXPECT_EQ(there.target->class_name, "chair");
  EXPECT_EQ(there.target->relation, "");  // "there" names no place
  const auto kitchen = parse("Count the chairs in the kitchen.");
  EXPECT_EQ(kitchen.family, Family::ObjectCounting);
  EXPECT_EQ(kitchen.target->relation, "in");
  EXPECT_EQ(kitchen.target->reference->room_id, "kitchen_1");
  const auto scoped = parse("How many chairs are in the living room?");
  EXPECT_EQ(scoped.target->reference->room_id, "living_1");
  // "this room" is the whole scene, not a qualifier.
  EXPECT_FALSE(parse("How many lamp(s) are in this room?").target->reference);
  EXPECT_EQ(parse("What is the number of trash cans in this room?").target->class_name, "trash can");
  // The "(s)" plural: "can" must not end the phrase, and "tv(s)" is not "tvs".
  EXPECT_EQ(parse("How many trash can(s) are in this room?").target->class_name, "trash can");
  const auto tvs = parse("How many tv(s) are in this room?").target;
  EXPECT_EQ(tvs->class_name, "tv");
  EXPECT_EQ(tvs->phrase, "tv(s)");
}

TEST(Paraphrases, AbsoluteDistance) {
  for (const char* question : {"How far is the sofa from the tv?", "How far apart are the sofa and the tv?",
                               "What is the distance between the sofa and the television (in meters)?",
                               "distance from the sofa to the tv"}) {
    const auto parsed = parse(question);
    EXPECT_EQ(parsed.family, Family::ObjectAbsDistance) << question;
    ASSERT_EQ(parsed.pair.size(), 2u) << question;
    EXPECT_EQ(parsed.pair[0].class_name, "sofa") << question;
    EXPECT_EQ(parsed.pair[1].class_name, "tv") << question;
  }
}

TEST(Paraphrases, ObjectAndRoomSize) {
  const auto bed = parse("How big is the bed?");
  EXPECT_EQ(bed.family, Family::ObjectSizeEstimation);
  EXPECT_EQ(bed.target->class_name, "bed");
  EXPECT_EQ(parse("What are the dimensions of the sofa?").family, Family::ObjectSizeEstimation);
  EXPECT_EQ(parse("How big is this room?").family, Family::RoomSizeEstimation);
  EXPECT_EQ(parse("How many square meters is this room?").family, Family::RoomSizeEstimation);
  const auto kitchen = parse("What is the floor area of the kitchen?");
  EXPECT_EQ(kitchen.family, Family::RoomSizeEstimation);
  ASSERT_TRUE(kitchen.room);
  EXPECT_EQ(kitchen.room->room_id, "kitchen_1");
}

TEST(Paraphrases, RelativeDistanceCandidatesFromEveryPlace) {
  const auto in_words = parse("Which of the tv, lamp or bed is farthest from the sofa?");
  EXPECT_EQ(in_words.family, Family::ObjectRelDistance);
  EXPECT_EQ(in_words.extremum, Extremum::Farthest);
  EXPECT_EQ(in_words.anchor->class_name, "sofa");
  ASSERT_EQ(in_words.candidates.size(), 3u);
  EXPECT_EQ(in_words.candidates[2].class_name, "bed");

  const auto after_colon = parse("Which object is nearest to the sofa: the tv, the lamp or the bed?");
  EXPECT_EQ(after_colon.extremum, Extremum::Closest);
  ASSERT_EQ(after_colon.candidates.size(), 3u);
  EXPECT_EQ(after_colon.candidates[0].class_name, "tv");

  const auto from_options = parse("Which object is the closest to the bed?", {"A. lamp", "B. sink"});
  ASSERT_EQ(from_options.candidates.size(), 2u);
  EXPECT_EQ(from_options.candidates[1].class_name, "sink");
  EXPECT_EQ(from_options.options[1].objects.at(0).class_name, "sink");
}

TEST(Paraphrases, RelativeDirectionVariantFromWordingOrOptions) {
  const auto easy = parse("Standing at the bed and looking at the tv, is the lamp on my left or right?");
  EXPECT_EQ(easy.family, Family::ObjectRelDirectionEasy);
  EXPECT_EQ(easy.standing->class_name, "bed");
  EXPECT_EQ(easy.facing->class_name, "tv");
  EXPECT_EQ(easy.target->class_name, "lamp");

  const auto medium = parse("If I stand by the sofa facing the tv, is the sink to my left, right, or behind me?");
  EXPECT_EQ(medium.family, Family::ObjectRelDirectionMedium);

  const std::vector<std::string> quadrants = {"A. front-left", "B. front-right", "C. back-left", "D. back-right"};
  const auto hard = parse("If I stand by the sofa facing the tv, where is the lamp?", quadrants);
  EXPECT_EQ(hard.family, Family::ObjectRelDirectionHard);
  EXPECT_EQ(hard.target->class_name, "lamp");
  EXPECT_EQ(hard.options[2].direction, "back-left");
  const auto by_options = parse("If I stand by the sofa facing the tv, where is the lamp?", {"left", "right", "back"});
  EXPECT_EQ(by_options.family, Family::ObjectRelDirectionMedium);
  EXPECT_FALSE(by_options.notes.empty());
}

TEST(Paraphrases, AppearanceOrder) {
  const auto parsed = parse("In what order do the sofa, the tv and the lamp first appear in the video?",
                            {"A. sofa, tv, lamp", "B. lamp, tv, sofa"});
  EXPECT_EQ(parsed.family, Family::ObjAppearanceOrder);
  ASSERT_EQ(parsed.categories.size(), 3u);
  EXPECT_EQ(parsed.categories[1].class_name, "tv");
  ASSERT_EQ(parsed.options[1].objects.size(), 3u);
  EXPECT_EQ(parsed.options[1].objects[0].class_name, "lamp");
}

TEST(Paraphrases, RouteWithFacingAwayAndAStatedTurn) {
  const auto parsed = parse(
      "You are a robot starting at the bed, facing away from the tv. Navigate to the sink. "
      "1. Turn left 2. Walk forward to the kitchen counter 3. [please fill in] 4. Go straight until the sink.",
      {"A. Turn Right", "B) turn back"});
  EXPECT_EQ(parsed.family, Family::RoutePlanning);
  const RouteRoles& route = *parsed.route;
  EXPECT_EQ(route.start.class_name, "bed");
  EXPECT_EQ(route.facing.class_name, "tv");
  EXPECT_EQ(route.facing_mode, FacingMode::BackTo);
  EXPECT_FALSE(route.facing_is_start);
  EXPECT_EQ(route.goal.class_name, "sink");
  ASSERT_EQ(route.steps.size(), 4u);
  EXPECT_EQ(route.steps[0].kind, RouteStep::Kind::Turn);
  EXPECT_EQ(*route.steps[0].turn, Turn::Left);
  EXPECT_EQ(route.steps[1].landmark.class_name, "counter");
  EXPECT_EQ(route.steps[2].kind, RouteStep::Kind::FillTurn);
  EXPECT_EQ(route.turns_to_fill, 1);
  EXPECT_EQ(parsed.options[1].letter, 'B');
  ASSERT_EQ(parsed.options[1].turns.size(), 1u);
  EXPECT_EQ(parsed.options[1].turns[0], Turn::Back);
}

// ---- class resolution rules ----

TEST(ClassResolution, SuffixHeadNounAmbiguityAndNoMatch) {
  const auto counter = parse("How many kitchen counters are in this room?").target;
  EXPECT_EQ(counter->class_name, "counter");
  EXPECT_EQ(counter->match, MatchRule::Suffix);
  // A class inside the phrase but not ending it is not the object: a tv stand is no tv.
  EXPECT_FALSE(parse("How many tv stands are in this room?").target->resolved());
  // No scene class ends in "bin", but the aliases "waste bin"/"garbage bin" of this scene's "trash can" do.
  const auto bin = parse("Where is the paper disposal bin?").target;
  EXPECT_EQ(bin->class_name, "trash can");
  EXPECT_EQ(bin->match, MatchRule::HeadNoun);
  const auto can = parse("Where is the recycling can?").target;
  EXPECT_EQ(can->class_name, "trash can");
  EXPECT_EQ(can->match, MatchRule::HeadNoun);
  const auto table = parse("Where is the end table?").target;
  EXPECT_FALSE(table->resolved());
  EXPECT_EQ(table->ambiguous, (std::vector<std::string>{"coffee table", "side table"}));
  EXPECT_EQ(parse("Where are the kitchen cabinets?").target->class_name, "kitchen cabinet");
  EXPECT_EQ(parse("Where is the unicorn?").target->match, MatchRule::None);
}

TEST(ClassResolution, ToJsonCarriesRolesOptionsAndMatches) {
  const auto parsed = parse("What color is the chair in the kitchen?", {"A. red", "B. blue"});
  const auto json = wire::to_json(parsed);
  EXPECT_EQ(json["family"], "visual_attribute");
  EXPECT_EQ(json["roles"]["attribute"], "color");
  EXPECT_EQ(json["roles"]["target"]["class"], "chair");
  EXPECT_EQ(json["roles"]["target"]["match"], "exact");
  EXPECT_EQ(json["roles"]["target"]["reference"]["room_id"], "kitchen_1");
  EXPECT_EQ(json["options"][1]["letter"], "B");
  EXPECT_EQ(json["options"][1]["text"], "blue");
  const auto unresolved = wire::to_json(parse("Where is the unicorn?"));
  EXPECT_TRUE(unresolved["roles"]["target"]["class"].is_null());
  EXPECT_FALSE(unresolved["roles"]["target"]["resolved"].get<bool>());
}

// ---- options ----

TEST(Options, LettersTextsAndBareTexts) {
  const auto parsed = parse("Which is the closest to the bed?", {"A. lamp", "B) sofa", "(C) tv", "D: sink"});
  ASSERT_EQ(parsed.options.size(), 4u);
  EXPECT_EQ(parsed.options[2].letter, 'C');
  EXPECT_EQ(parsed.options[2].text, "tv");
  EXPECT_EQ(parsed.options[3].text, "sink");
  const auto bare = parse("Which is the closest to the bed?", {"lamp", "  sofa  "});
  EXPECT_EQ(bare.options[1].letter, 'B');
  EXPECT_EQ(bare.options[1].text, "sofa");
}

TEST(Options, BadOptionsAre400NamingTheOption) {
  auto [kind, message] = error_of([] { parse("Where is the lamp?", {"A. left", "  "}); });
  EXPECT_EQ(kind, ErrorKind::BadArgument);
  EXPECT_NE(message.find("options[1]"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] { parse("Where is the lamp?", {"A. left", "a) right"}); });
  EXPECT_EQ(kind, ErrorKind::BadArgument);
  EXPECT_NE(message.find("options[1] repeats the letter 'A'"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] { parse("Where is the lamp?", {"B."}); });
  EXPECT_EQ(kind, ErrorKind::BadArgument);
  EXPECT_NE(message.find("options[0]"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] { parse("Where is the lamp?", std::vector<std::string>(27, "x")); });
  EXPECT_EQ(kind, ErrorKind::BadArgument);
}

// ---- bad questions ----

TEST(BadQuestions, EmptyIs400) {
  for (const char* question : {"", "   ", "\n\t "}) {
    const auto [kind, message] = error_of([&] { parse(question); });
    EXPECT_EQ(kind, ErrorKind::BadArgument);
    EXPECT_NE(message.find("question"), std::string::npos);
  }
}

TEST(BadQuestions, GarbageAndUnicodeAre422SayingWhatWasNotUnderstood) {
  for (const char* question :
       {"asdf qwer zxcv", "?!?!", "Tell me a joke about penguins.", "日本語の質問ですか？", "🙂🙃🙂 ¿qué?",
        "\xff\xfe\x80 broken utf-8 \xc3"}) {
    const auto [kind, message] = error_of([&] { parse(question); });
    EXPECT_EQ(kind, ErrorKind::Unparseable) << question;
    EXPECT_NE(message.find("not understood"), std::string::npos) << message;
  }
}

TEST(BadQuestions, VeryLongInputIs422) {
  std::string huge;
  while (huge.size() < 20000) huge += "How many chairs are in this room? ";
  auto [kind, message] = error_of([&] { parse(huge); });
  EXPECT_EQ(kind, ErrorKind::Unparseable);
  EXPECT_NE(message.find("bytes"), std::string::npos) << message;
  // Long but under the cap, and no question in it: still a plain 422.
  const std::string words(3900, 'a');
  std::tie(kind, message) = error_of([&] { parse(words); });
  EXPECT_EQ(kind, ErrorKind::Unparseable);
}

TEST(BadQuestions, FormsMissingAPartSayWhichPart) {
  auto [kind, message] = error_of([] {
    parse("You are a robot. Navigate to the sink. 1. [please fill in] 2. Go forward until the sink.");
  });
  EXPECT_EQ(kind, ErrorKind::Unparseable);
  EXPECT_NE(message.find("where the robot starts"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] {
    parse("You are a robot beginning at the bed and facing the tv. Navigate to the sink. "
          "1. Turn left 2. Go forward until the sink.");
  });
  EXPECT_NE(message.find("no '[please fill in]'"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] { parse("What will be the appearance order of the following: sofa?"); });
  EXPECT_EQ(kind, ErrorKind::Unparseable);
  EXPECT_NE(message.find("need at least 2"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] { parse("Which object is the closest to the bed?"); });
  EXPECT_NE(message.find("no candidate objects"), std::string::npos) << message;
  std::tie(kind, message) = error_of([] { parse("If I am standing by the bed and facing the tv, tell me a story."); });
  EXPECT_NE(message.find("which object is asked about"), std::string::npos) << message;
}
