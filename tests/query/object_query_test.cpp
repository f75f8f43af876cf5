// The open "what / which" object family (ScanQA's Object and Other classes):
// which objects it finds in the text, and that it never shadows a family
// tried before it.
#include <gtest/gtest.h>

#include "common/error.h"
#include "labelled_scene.h"
#include "query/query.h"

namespace graft::query {
namespace {

const scene::Scene& room() {
  static const scene::Scene scene = graft::testing::labelled_scene(
      "room", {"desk", "laptop", "bed", "chair", "curtain", "coffee table", "kitchen cabinet", "refrigerator"});
  return scene;
}

ParsedQuestion parse(const std::string& question) { return parse_question(question, {}, room()); }

std::vector<std::string> classes(const ParsedQuestion& parsed) {
  std::vector<std::string> out;
  for (const Mention& m : parsed.categories) out.push_back(m.class_name);
  return out;
}

TEST(ObjectQuery, WhatIsOnAnObject) {
  const auto parsed = parse("What is on the desk?");
  EXPECT_EQ(parsed.family, Family::ObjectQuery);
  EXPECT_STREQ(family_name(parsed.family), "object_query");
  ASSERT_TRUE(parsed.target);
  EXPECT_EQ(parsed.target->class_name, "desk");
  EXPECT_EQ(classes(parsed), std::vector<std::string>{"desk"});
}

TEST(ObjectQuery, EveryNamedObjectInOrderWithoutRepeats) {
  EXPECT_EQ(classes(parse("Which chair is next to the bed?")), (std::vector<std::string>{"chair", "bed"}));
  // "coffee table" is one object (the longest run), "curtains" a plural,
  // the second "chair" a repeat.
  EXPECT_EQ(classes(parse("What is between the coffee table and the curtains, near the chair and a chair?")),
            (std::vector<std::string>{"coffee table", "curtain", "chair"}));
  // Synonyms resolve as everywhere else.
  EXPECT_EQ(classes(parse("What is placed on top of the fridge?")), std::vector<std::string>{"refrigerator"});
  EXPECT_EQ(parse("what is in the corner by the kitchen cabinets").target->class_name, "kitchen cabinet");
}

TEST(ObjectQuery, EarlierFamiliesKeepTheirQuestions) {
  EXPECT_EQ(parse("What color is the chair?").family, Family::VisualAttribute);
  EXPECT_EQ(parse("What kind of table is it?").family, Family::VisualAttribute);
  EXPECT_EQ(parse("Where is the laptop?").family, Family::ObjectLocation);
  EXPECT_EQ(parse("How many chairs are there?").family, Family::ObjectCounting);
}

TEST(ObjectQuery, NoObjectOfTheSceneOrNoWhWordIsNotUnderstood) {
  for (const char* question : {"What is the meaning of life?", "Tell me what is on the desk.", "What?"}) {
    try {
      parse(question);
      ADD_FAILURE() << question << " was understood";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Unparseable) << question;
    }
  }
}

}  // namespace
}  // namespace graft::query
