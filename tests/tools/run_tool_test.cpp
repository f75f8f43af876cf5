// run_tool: JSON arguments in, JSON results out; every bad argument named; and
// the OpenAI function definitions the arguments are checked against.
#include <gtest/gtest.h>

#include "test_scene.h"
#include "tools/tools.h"
#include "wire/wire.h"

namespace graft::tools {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::kitchen_scene;

class RunToolTest : public ::testing::Test {
 protected:
  scene::Scene scene = kitchen_scene();

  // The error run_tool throws for these arguments, checked to be a 400 naming
  // the tool and the argument's JSON pointer, with `problem` in the message.
  void expect_bad_argument(const std::string& tool, const json& args, const std::string& pointer,
                           const std::string& problem = "") {
    SCOPED_TRACE(tool + " " + args.dump());
    const Error e = error_of([&] { wire::run_tool(scene, tool, args); });
    EXPECT_EQ(e.kind(), ErrorKind::BadArgument) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("tool '" + tool + "': ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    EXPECT_EQ(graft::wire::to_json(e.details())["field"], pointer);
    EXPECT_EQ(graft::wire::to_json(e.details())["tool"], tool);
  }
};

TEST_F(RunToolTest, DefinitionsAreOpenAiFunctions) {
  const json definitions = wire::tool_definitions();
  ASSERT_EQ(definitions.size(), 5u);
  EXPECT_EQ(wire::tool_names(), (std::vector<std::string>{"count", "size", "distance", "proximity", "room"}));
  for (size_t i = 0; i < definitions.size(); ++i) {
    const json& d = definitions[i];
    EXPECT_EQ(d["type"], "function");
    EXPECT_EQ(d["function"]["name"], wire::tool_names()[i]);
    EXPECT_FALSE(d["function"]["description"].get<std::string>().empty());
    const json& parameters = d["function"]["parameters"];
    EXPECT_EQ(parameters["type"], "object");
    EXPECT_EQ(parameters["additionalProperties"], false);
    for (const auto& required : parameters["required"]) {
      EXPECT_TRUE(parameters["properties"].contains(required)) << required;
    }
  }
  EXPECT_EQ(definitions[2]["function"]["parameters"]["required"], json({"class_a", "class_b"}));
  EXPECT_EQ(definitions[3]["function"]["parameters"]["properties"]["candidates"]["type"], "array");
}

TEST_F(RunToolTest, CountResult) {
  const json all = wire::run_tool(scene, "count", json::object());
  EXPECT_EQ(all["classes"].size(), 6u);
  const json chairs = wire::run_tool(scene, "count", {{"class", "chair"}});
  EXPECT_EQ(chairs, json::parse(R"({"classes":[{"label":"chair","count":3,
                                    "instance_ids":["chair_1","chair_2","chair_3"]}]})"));
  // A null optional argument is the same as leaving it out.
  EXPECT_EQ(wire::run_tool(scene, "count", {{"class", nullptr}}), all);
}

TEST_F(RunToolTest, SizeResult) {
  const json table = wire::run_tool(scene, "size", {{"class", "table"}});
  EXPECT_EQ(table["object_id"], "table_1");
  EXPECT_DOUBLE_EQ(table["longest"].get<double>(), 1.6);
  EXPECT_DOUBLE_EQ(table["height"].get<double>(), 0.75);
  EXPECT_EQ(wire::run_tool(scene, "size", {{"object_id", "chair_2"}})["label"], "chair");
}

TEST_F(RunToolTest, DistanceResultHasPointsAsTriples) {
  const json d = wire::run_tool(scene, "distance", {{"class_a", "table"}, {"class_b", "chair"}});
  EXPECT_NEAR(d["distance"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(d["object_a"], "table_1");
  EXPECT_EQ(d["object_b"], "chair_1");
  EXPECT_EQ(d["class_a"], "table");
  ASSERT_EQ(d["point_a"].size(), 3u);
  EXPECT_NEAR(d["point_a"][0].get<double>(), 2.8, 1e-12);
  EXPECT_NEAR(d["point_b"][0].get<double>(), 3.1, 1e-12);
}

TEST_F(RunToolTest, ProximityResult) {
  const json p = wire::run_tool(scene, "proximity", {{"anchor", "table"}, {"candidates", {"sofa", "cup", "chair"}}});
  EXPECT_EQ(p["nearest"], "cup");
  EXPECT_EQ(p["farthest"], "sofa");
  ASSERT_EQ(p["ranking"].size(), 3u);
  EXPECT_EQ(p["ranking"][1]["candidate"], "chair");
  EXPECT_EQ(p["ranking"][1]["object_b"], "chair_1");
  EXPECT_EQ(p["ranking"][0]["distance"], 0.0);
}

TEST_F(RunToolTest, RoomResult) {
  const json all = wire::run_tool(scene, "room", json::object());
  EXPECT_EQ(all["rooms"].size(), 3u);
  EXPECT_DOUBLE_EQ(all["total_floor_area"].get<double>(), 40.5);
  const json kitchen = wire::run_tool(scene, "room", {{"room_id", "kitchen"}});
  EXPECT_EQ(kitchen["rooms"][0]["area_source"], "polygon");
  EXPECT_DOUBLE_EQ(kitchen["rooms"][0]["floor_area"].get<double>(), 19.0);
}

TEST_F(RunToolTest, UnknownToolIsNotFoundListingTools) {
  const Error e = error_of([&] { wire::run_tool(scene, "volume", json::object()); });
  EXPECT_EQ(e.kind(), ErrorKind::NotFound);
  EXPECT_NE(std::string(e.what()).find("count, size, distance, proximity, room"), std::string::npos);
  EXPECT_EQ(graft::wire::to_json(e.details())["tools"].size(), 5u);
}

TEST_F(RunToolTest, ArgumentsMustBeAnObject) {
  for (const json& args : {json::array({"table"}), json("table"), json(nullptr), json(3)}) {
    const Error e = error_of([&] { wire::run_tool(scene, "count", args); });
    EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
    EXPECT_NE(std::string(e.what()).find("tool 'count': /: must be an object, got "), std::string::npos)
        << e.what();
    EXPECT_EQ(graft::wire::to_json(e.details())["field"], "/");
  }
}

TEST_F(RunToolTest, MissingRequiredArguments) {
  expect_bad_argument("distance", {{"class_a", "table"}}, "/class_b", "/class_b: is required");
  expect_bad_argument("distance", {{"class_a", "table"}, {"class_b", nullptr}}, "/class_b", "is required");
  expect_bad_argument("proximity", {{"candidates", {"sofa"}}}, "/anchor", "is required");
  expect_bad_argument("proximity", {{"anchor", "table"}}, "/candidates", "is required");
}

TEST_F(RunToolTest, MistypedArguments) {
  expect_bad_argument("distance", {{"class_a", 3}, {"class_b", "sofa"}}, "/class_a",
                      "/class_a: must be a non-empty string, got integer");
  expect_bad_argument("distance", {{"class_a", "table"}, {"class_b", ""}}, "/class_b",
                      "must be a non-empty string");
  expect_bad_argument("count", {{"class", json::array({"chair"})}}, "/class", "got array");
  expect_bad_argument("room", {{"room_id", 1}}, "/room_id");
  expect_bad_argument("proximity", {{"anchor", "table"}, {"candidates", "sofa"}}, "/candidates",
                      "must be an array, got string");
  expect_bad_argument("proximity", {{"anchor", "table"}, {"candidates", json::array()}}, "/candidates",
                      "must be a non-empty array of strings");
  expect_bad_argument("proximity", {{"anchor", "table"}, {"candidates", {"sofa", 7}}}, "/candidates/1",
                      "must be a non-empty string, got integer");
  // A key with "/" or "~" is escaped in its pointer (RFC 6901).
  expect_bad_argument("count", {{"a/b~c", 1}}, "/a~1b~0c", "is not an argument of this tool");
}

TEST_F(RunToolTest, UnknownArgumentsAreRejected) {
  expect_bad_argument("count", {{"class_name", "chair"}}, "/class_name",
                      "is not an argument of this tool (its arguments: class)");
  expect_bad_argument("distance", {{"class_a", "table"}, {"class_b", "sofa"}, {"unit", "cm"}}, "/unit");
}

TEST_F(RunToolTest, SizeNeedsExactlyOneOfClassAndObjectId) {
  expect_bad_argument("size", json::object(), "/class", "exactly one of");
  expect_bad_argument("size", {{"class", "table"}, {"object_id", "table_1"}}, "/class");
  // An object_id has to be an object id, not a class name.
  EXPECT_EQ(error_of([&] { wire::run_tool(scene, "size", {{"object_id", "table"}}); }).kind(),
            ErrorKind::NotFound);
}

TEST_F(RunToolTest, ToolErrorsPassThrough) {
  EXPECT_EQ(error_of([&] { wire::run_tool(scene, "size", {{"class", "chair"}}); }).kind(),
            ErrorKind::BadArgument);
  EXPECT_EQ(error_of([&] { wire::run_tool(scene, "distance", {{"class_a", "piano"}, {"class_b", "sofa"}}); }).kind(),
            ErrorKind::NotFound);
  EXPECT_EQ(error_of([&] { wire::run_tool(scene, "room", {{"room_id", "garage"}}); }).kind(), ErrorKind::NotFound);
}

}  // namespace
}  // namespace graft::tools
