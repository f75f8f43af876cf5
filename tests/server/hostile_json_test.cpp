// Hostile JSON against the real graft-server binary: every route family gets
// deep nesting, non-finite and huge numbers, NUL bytes, oversized strings,
// arrays and objects, wrong types, unknown and null fields and non-object
// bodies. Each case asserts the exact status, error.type and details.field,
// and that /health still answers afterwards. Refusals depend on who sent the
// bytes: a client gets a 400 naming the field, a model (the real mock model
// server) a 502, a scene file an entry under `failed` while the others load.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <optional>

#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// `levels` nested arrays around `inner`.
std::string nested(int levels, const std::string& inner = "") {
  return std::string(levels, '[') + inner + std::string(levels, ']');
}

// "/0" repeated: the pointer into nested arrays.
std::string zeros(int levels) {
  std::string out;
  for (int i = 0; i < levels; ++i) out += "/0";
  return out;
}

// The depth limit (64) counts the root as level 1, so the first refused
// container is at level 65: below a member array at level `level`, that is
// the one 65 - level items further in.
std::string deep_pointer(const std::string& member, int level) { return member + zeros(65 - level); }

constexpr int kDeep = 60000;  // about 120 KB of brackets: under the 1 MiB body limit

struct Case {
  std::string name;
  std::string path;
  std::string body;
  int status;
  std::string type;                  // error.type; empty for a 2xx
  std::optional<std::string> field;  // details.field; nullopt: the error has none to give
  std::string needle;                // in error.message
  json script = nullptr;             // mock model replies for this case
};

const std::string kTools = "/v1/scenes/test_apartment/tools/";
const std::string kDirection = "/v1/scenes/test_apartment/bev/relative-direction";
const std::string kRoute = "/v1/scenes/test_apartment/bev/route";
const std::string kRank = "/v1/scenes/test_apartment/frames/rank";
const std::string kOrder = "/v1/scenes/test_apartment/appearance-order";
const std::string kAnswer = "/v1/answer";
const std::string kCount = R"("scene_id":"test_apartment","question":"How many chair(s) are in this room?")";
const std::string kChat = "/v1/chat/completions";
const std::string kAsk =
    R"("model":"graft/test_apartment","messages":[{"role":"user","content":"How many chair(s) are in this room?"}])";
const std::string kInvalid = "invalid_request_error";

std::vector<Case> client_cases() {
  const std::string big(1000000, 'a');  // 1 MB: under the body limit, over limits.request_json
  std::string many_members = "{";
  for (int i = 0; i < 1001; ++i) many_members += (i ? ",\"m" : "\"m") + std::to_string(i) + "\":1";
  many_members += "}";
  std::string many_items = "[";
  for (int i = 0; i < 10001; ++i) many_items += i ? ",\"sofa\"" : "\"sofa\"";
  many_items += "]";
  const std::string nul_raw = std::string("{\"class\":\"ch") + '\0' + "air\"}";

  return {
      // Tools.
      {"tools: body nested 60,000 deep", kTools + "count", nested(kDeep), 400, kInvalid, zeros(64),
       "nested deeper than 64 levels"},
      {"tools: argument nested 60,000 deep", kTools + "count", "{\"class\":" + nested(kDeep) + "}", 400,
       kInvalid, deep_pointer("/class", 2), "nested deeper than 64 levels"},
      {"tools: NaN literal", kTools + "distance", R"({"class_a":NaN,"class_b":"sofa"})", 400, kInvalid,
       "/class_a", "invalid JSON"},
      {"tools: Infinity literal", kTools + "distance", R"({"class_a":"table","class_b":Infinity})", 400,
       kInvalid, "/class_b", "invalid JSON"},
      {"tools: -Infinity in an array", kTools + "proximity", R"({"anchor":"table","candidates":[-Infinity]})",
       400, kInvalid, "/candidates/0", "invalid JSON"},
      {"tools: 1e400", kTools + "distance", R"({"class_a":1e400,"class_b":"sofa"})", 400, kInvalid, "/class_a",
       "number is not finite"},
      {"tools: raw NUL byte in a string", kTools + "count", nul_raw, 400, kInvalid, "/class", "invalid JSON"},
      {"tools: escaped NUL names no class", kTools + "count", R"({"class":"ch\u0000air"})", 404,
       "not_found_error", std::nullopt, "class 'ch"},
      {"tools: 1 MB string", kTools + "count", "{\"class\":\"" + big + "\"}", 400, kInvalid, "/class",
       "string longer than 65536 bytes"},
      {"tools: 1 MB key", kTools + "count", "{\"" + big + "\":1}", 400, kInvalid, "/",
       "has a key longer than 65536 bytes"},
      {"tools: integer beyond 64 bits where a string goes", kTools + "count",
       R"({"class":18446744073709551616})", 400, kInvalid, "/class", "must be a non-empty string, got number"},
      {"tools: wrong type", kTools + "distance", R"({"class_a":3,"class_b":"sofa"})", 400, kInvalid,
       "/class_a", "must be a non-empty string, got integer"},
      {"tools: unknown field", kTools + "count", R"({"class_name":"chair"})", 400, kInvalid, "/class_name",
       "is not an argument of this tool"},
      {"tools: key with / and ~ in its pointer", kTools + "count", R"({"a/b~c":1})", 400, kInvalid,
       "/a~1b~0c", "is not an argument of this tool"},
      {"tools: null optional field is absent", kTools + "count", R"({"class":null})", 200, "", std::nullopt,
       ""},
      {"tools: room_id null is the whole scene", kTools + "room", R"({"room_id":null})", 200, "", std::nullopt, ""},
      {"tools: null required field", kTools + "distance", R"({"class_a":null,"class_b":"sofa"})", 400,
       kInvalid, "/class_a", "is required"},
      {"tools: array body", kTools + "count", "[1,2]", 400, kInvalid, "/", "must be an object, got array"},
      {"tools: string body", kTools + "count", "\"count\"", 400, kInvalid, "/", "must be an object, got string"},
      {"tools: null body", kTools + "count", "null", 400, kInvalid, "/", "must be an object, got null"},
      {"tools: number body", kTools + "count", "42", 400, kInvalid, "/", "must be an object, got integer"},
      {"tools: trailing garbage", kTools + "count", "{} x", 400, kInvalid, "/", "invalid JSON"},
      {"tools: invalid UTF-8", kTools + "count", "{\"class\":\"\xff\xfe\"}", 400, kInvalid, "/class",
       "invalid JSON"},
      {"tools: array over the item limit", kTools + "proximity",
       "{\"anchor\":\"table\",\"candidates\":" + many_items + "}", 400, kInvalid, "/candidates",
       "array has more than 10000 items"},
      {"tools: object over the member limit", kTools + "count", many_members, 400, kInvalid, "/",
       "object has more than 1000 members"},

      // BEV.
      {"bev: width 2^32 + 640 is not 640", kDirection,
       R"({"standing":"table","facing":"sofa","target":"stove","width":4294967936})", 400, kInvalid, "/width",
       "must be an integer in [1, 1073741824], got 4294967936"},
      {"bev: fractional width", kDirection, R"({"standing":"table","facing":"sofa","target":"stove","width":640.5})",
       400, kInvalid, "/width", "must be an integer"},
      {"bev: classes nested 60,000 deep", kDirection,
       R"({"standing":"table","facing":"sofa","target":"stove","classes":)" + nested(kDeep) + "}", 400, kInvalid,
       deep_pointer("/classes", 2), "nested deeper than 64 levels"},
      {"bev: empty class name", kDirection, R"({"standing":"table","facing":"sofa","target":"stove","classes":[""]})",
       400, kInvalid, "/classes/0", "must be a non-empty string"},
      {"bev: null required field", kDirection, R"({"standing":null,"facing":"sofa","target":"stove"})", 400,
       kInvalid, "/standing", "is required"},
      {"bev: null optional fields are absent", kDirection,
       R"({"standing":"table","facing":"sofa","target":"stove","classes":null,"width":null,"height":null})", 200,
       "", std::nullopt, ""},
      {"bev: route's null optional fields are absent", kRoute,
       R"({"start":"sofa","facing":"table","target":"stove","facing_mode":null,"waypoints":null,"width":null,"height":null})",
       200, "", std::nullopt, ""},
      {"bev: facing_mode of the wrong type", kRoute, R"({"start":"sofa","facing":"table","target":"stove","facing_mode":7})",
       400, kInvalid, "/facing_mode", "must be a string, got integer"},
      {"bev: unknown field", kRoute, R"({"start":"sofa","facing":"table","target":"stove","via":["x"]})", 400,
       kInvalid, "/via", "unknown field"},
      {"bev: a canvas over the cap costs nothing", kRoute,
       R"({"start":"sofa","facing":"table","target":"stove","width":4096,"height":4096})", 400, kInvalid, "/width",
       "between 128 and 2048 pixels (the limit bev.max_width)"},
      {"bev: a tall canvas over the cap", kDirection,
       R"({"standing":"table","facing":"sofa","target":"stove","width":640,"height":2049})", 400, kInvalid, "/height",
       "bev.max_height"},

      // Ego: frames/rank and appearance-order.
      {"ego: params nested 60,000 deep", kRank, R"({"classes":["sofa"],"params":)" + nested(kDeep) + "}", 400,
       kInvalid, deep_pointer("/params", 2), "nested deeper than 64 levels"},
      {"ego: a parameter nested 60,000 deep", kOrder,
       R"({"classes":["sofa"],"params":{"d_min":)" + nested(kDeep) + "}}", 400, kInvalid,
       deep_pointer("/params/d_min", 3), "nested deeper than 64 levels"},
      {"ego: k 2^32 + 5 is not 5", kRank, R"({"classes":["sofa"],"k":4294967301})", 400, kInvalid, "/k",
       "must be an integer in [1, 1000000], got 4294967301"},
      {"ego: negative k", kRank, R"({"classes":["sofa"],"k":-1})", 400, kInvalid, "/k", "got -1"},
      {"ego: min_corners beyond int", kRank, R"({"classes":["sofa"],"params":{"min_corners":4294967298}})", 400,
       kInvalid, "/params/min_corners", "must be an integer in [0, 8], got 4294967298"},
      {"ego: d_max 1e400", kOrder, R"({"classes":["sofa"],"params":{"d_max":1e400}})", 400, kInvalid,
       "/params/d_max", "number is not finite"},
      {"ego: NaN parameter", kOrder, R"({"classes":["sofa"],"params":{"cos_tau":NaN}})", 400, kInvalid,
       "/params/cos_tau", "invalid JSON"},
      {"ego: unknown parameter", kRank, R"({"classes":["sofa"],"params":{"fov":60}})", 400, kInvalid,
       "/params/fov", "unknown field"},
      {"ego: params null is absent", kRank, R"({"classes":["sofa"],"params":null,"k":null})", 200, "",
       std::nullopt, ""},
      {"ego: appearance-order params null is absent", kOrder, R"({"classes":["sofa"],"params":null})", 200, "",
       std::nullopt, ""},
      {"ego: params of the wrong type", kOrder, R"({"classes":["sofa"],"params":[1,2]})", 400, kInvalid,
       "/params", "must be an object, got array"},
      {"ego: classes null means none", kOrder, R"({"classes":null})", 400, kInvalid, "/classes",
       "give at least one class"},
      {"ego: unknown field", kOrder, R"({"classes":["sofa"],"object_ids":["sofa_1"]})", 400, kInvalid,
       "/object_ids", "unknown field"},

      // Answer.
      {"answer: options null is absent", kAnswer, "{" + kCount + ",\"options\":null}", 200, "", std::nullopt, ""},
      {"answer: null optional fields are absent", kAnswer,
       "{" + kCount + ",\"backbone\":null,\"routing\":null,\"method\":null,\"k\":null,\"include_evidence\":null}",
       200, "", std::nullopt, ""},
      {"answer: k 2^32 + 5", kAnswer, "{" + kCount + ",\"k\":4294967301}", 400, kInvalid, "/k",
       "got 4294967301"},
      {"answer: k out of the orchestrator's range", kAnswer, "{" + kCount + ",\"k\":1000}", 400, kInvalid, "/k",
       "'k' must be between 1 and"},
      {"answer: 1 MB question", kAnswer, "{\"scene_id\":\"test_apartment\",\"question\":\"" + big + "\"}", 400,
       kInvalid, "/question", "string longer than 65536 bytes"},
      {"answer: options nested 60,000 deep", kAnswer, "{" + kCount + ",\"options\":" + nested(kDeep) + "}", 400,
       kInvalid, deep_pointer("/options", 2), "nested deeper than 64 levels"},
      {"answer: option of the wrong type", kAnswer, "{" + kCount + ",\"options\":[1,2]}", 400, kInvalid,
       "/options/0", "must be a non-empty string, got integer"},
      {"answer: include_evidence a string", kAnswer, "{" + kCount + ",\"include_evidence\":\"yes\"}", 400,
       kInvalid, "/include_evidence", "must be true or false, got string"},
      {"answer: scene_id a number", kAnswer, R"({"scene_id":7,"question":"How many chair(s) are in this room?"})",
       400, kInvalid, "/scene_id", "must be a non-empty string, got integer"},
      {"answer: unknown backbone", kAnswer, "{" + kCount + ",\"backbone\":\"oracle\"}", 400, kInvalid,
       "/backbone", "must be one of rules, mllm"},
      {"answer: 1e400 as k", kAnswer, "{" + kCount + ",\"k\":1e400}", 400, kInvalid, "/k", "number is not finite"},
      {"answer: array body", kAnswer, "[]", 400, kInvalid, "/", "must be an object, got array"},
      // The chat completions front door: the same reader, the pointers of its own body.
      {"chat: null optional members are absent", kChat,
       "{" + kAsk + ",\"stream\":null,\"n\":null,\"graft\":null,\"temperature\":null}", 200, "", std::nullopt, ""},
      {"chat: 1 MB question", kChat,
       R"({"model":"graft/test_apartment","messages":[{"role":"user","content":")" + big + "\"}]}", 400, kInvalid,
       "/messages/0/content", "string longer than 65536 bytes"},
      {"chat: messages nested 60,000 deep", kChat, "{\"model\":\"graft/test_apartment\",\"messages\":" + nested(kDeep) + "}",
       400, kInvalid, deep_pointer("/messages", 2), "nested deeper than 64 levels"},
      {"chat: 10,001 content parts", kChat,
       R"({"model":"graft/test_apartment","messages":[{"role":"user","content":)" + many_items + "}]}", 400, kInvalid,
       "/messages/0/content", "more than 10000 items"},
      {"chat: graft.k 2^32 + 5", kChat, "{" + kAsk + ",\"graft\":{\"k\":4294967301}}", 400, kInvalid, "/graft/k",
       "got 4294967301"},
      {"chat: unknown graft.backbone", kChat, "{" + kAsk + ",\"graft\":{\"backbone\":\"oracle\"}}", 400, kInvalid,
       "/graft/backbone", "must be one of rules, mllm"},
      {"chat: model a number", kChat, R"({"model":7,"messages":[]})", 400, kInvalid, "/model",
       "must be a non-empty string, got integer"},
  };
}

// Replies from the real mock model: what the model sends is its fault, a 502.
std::vector<Case> model_cases() {
  const std::string routed = "{" + kCount + ",\"routing\":\"model\"}";
  const std::string answered = "{" + kCount + ",\"backbone\":\"mllm\"}";
  auto tool_call = [](const std::string& name, const json& arguments) {
    return json::array({{{"tool_call", {{"name", name}, {"arguments", arguments}}}}});
  };
  auto raw_reply = [](const std::string& body) {
    return json::array({{{"fault", "malformed"}, {"body", body}}});
  };
  return {
      {"model: tool-call arguments nested 100,000 deep", kAnswer, routed, 502, "upstream_error", std::nullopt,
       "nested deeper than 64 levels", tool_call("count", nested(100000))},
      {"model: tool-call arguments with NaN", kAnswer, routed, 502, "upstream_error", std::nullopt,
       "invalid JSON", tool_call("count", R"({"class":NaN})")},
      {"model: tool-call k 2^32 + 5", kAnswer, routed, 502, "upstream_error", "/k", "got 4294967301",
       tool_call("ego_frames", R"({"classes":["sofa"],"k":4294967301})")},
      {"model: tool-call argument of the wrong type", kAnswer, routed, 502, "upstream_error", "/class",
       "/class: must be a non-empty string, got integer", tool_call("count", json{{"class", 7}})},
      {"model: tool-call arguments not an object", kAnswer, routed, 502, "upstream_error", std::nullopt,
       "is not a JSON object", tool_call("count", "[1]")},
      {"model: reply nested 100,000 deep", kAnswer, answered, 502, "upstream_error", std::nullopt,
       "nested deeper than 64 levels",
       raw_reply(R"({"choices":[{"message":{"role":"assistant","content":)" + nested(100000) + "}}]}")},
      {"model: reply with 1e400", kAnswer, answered, 502, "upstream_error", std::nullopt, "number is not finite",
       raw_reply(R"({"choices":[{"message":{"role":"assistant","content":"B"}}],"usage":{"prompt_tokens":1e400}})")},
      {"model: reply with NaN", kAnswer, answered, 502, "upstream_error", std::nullopt, "invalid JSON",
       raw_reply(R"({"choices":[{"message":{"role":"assistant","content":NaN}}]})")},
  };
}

class HostileJsonTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("hostile_json"));
    fs::create_directories(*dir_ / "scenes");
    write_json(*dir_ / "scenes" / "apartment.json", apartment_scene());
    mock_ = new mock_model::MockProcess();
    write_config(*dir_ / "graft.json",
                 {{"model", {{"base_url", mock_->base_url()}, {"model", "mock-vlm"}, {"timeout_s", 5}, {"attempt_timeout_s", 5},
                             {"retries", 0}, {"api_key_env", "GRAFT_TEST_UNSET_KEY"}}}});
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*dir_ / "graft.json").string(), "--scenes",
                                 (*dir_ / "scenes").string(), "--port", "0"},
                                *dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete mock_;
    delete dir_;
  }

  void run(const std::vector<Case>& cases) {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(30, 0);
    for (const Case& c : cases) {
      SCOPED_TRACE(c.name);
      mock_->reset();
      if (!c.script.is_null()) mock_->script(c.script);
      const Reply r = to_reply(client.Post(c.path.c_str(), c.body, "application/json"));
      ASSERT_EQ(r.status, c.status) << r.raw.substr(0, 600);
      if (!c.type.empty()) {
        const json& error = r.body["error"];
        EXPECT_EQ(error["code"], c.status);
        EXPECT_EQ(error["type"], c.type) << r.raw.substr(0, 600);
        const std::string message = error.value("message", "");
        EXPECT_NE(message.find(c.needle), std::string::npos) << message.substr(0, 600);
        // Messages name the fault; they never echo megabytes back.
        EXPECT_LT(r.raw.size(), 200000u);
        if (c.field) {
          EXPECT_EQ(error["details"]["field"], *c.field) << r.raw.substr(0, 600);
        } else {
          EXPECT_FALSE(error.contains("details") && error["details"].contains("field")) << r.raw.substr(0, 600);
        }
      }
      if (!c.script.is_null()) {
        EXPECT_EQ(mock_->pending_script(), 0u) << "the model was not asked";
      }
      ASSERT_EQ(get(client, "/health").status, 200) << "the server went down";
    }
  }

  static fs::path* dir_;
  static mock_model::MockProcess* mock_;
  static ServerProcess* server_;
};

fs::path* HostileJsonTest::dir_ = nullptr;
mock_model::MockProcess* HostileJsonTest::mock_ = nullptr;
ServerProcess* HostileJsonTest::server_ = nullptr;

TEST_F(HostileJsonTest, ClientBodiesAreRefusedNamingFieldAndLimit) { run(client_cases()); }

TEST_F(HostileJsonTest, ModelRepliesAreUpstreamErrors) { run(model_cases()); }

// Scene files: each bad file is listed under `failed` with its JSON pointer,
// every other scene loads, and /ready turns 200.
TEST(HostileSceneFiles, EachBadFileIsListedAndTheOthersLoad) {
  const fs::path dir = make_temp_dir("hostile_scenes");
  const fs::path scenes = dir / "scenes";
  fs::create_directories(scenes);
  write_json(scenes / "good.json", apartment_scene());
  const std::string text = apartment_scene().dump();
  auto replaced = [&text](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string out = text;
    return at == std::string::npos ? out : out.replace(at, from.size(), to);
  };
  // The first object's "class" and first frame's fields, as dump() writes them.
  const json first_object = apartment_scene()["objects"][0];
  const std::string first_class = "\"class\":" + first_object["class"].dump();
  const std::string first_extents = "\"extents\":" + first_object["box"]["extents"].dump();
  json vsibench = vsibench_meta();
  vsibench["scene0999_00"]["room_size"] = 123.25;  // a marker, replaced by 1e400 below
  const std::string vsibench_text = vsibench.dump();

  struct FileCase {
    std::string file;
    std::string text;
    std::string json_path;
    std::string problem;
  };
  const std::vector<FileCase> cases = {
      {"extent_1e309.json", replaced(first_extents, "\"extents\":[1e309,1,1]"), "/objects/0/box/extents/0",
       "number is not finite"},
      {"deep_attributes.json",
       replaced(first_class, first_class + ",\"attributes\":{\"x\":" + nested(100000) + "}"),
       "/objects/0/attributes/x" + zeros(60), "nested deeper than 64 levels"},
      {"frame_index_2_32.json", replaced("\"index\":0", "\"index\":4294967296"), "/frames/0/index",
       "must be an integer in [0, 2147483647], got 4294967296"},
      {"nan_timestamp.json", replaced("\"timestamp\":0.0", "\"timestamp\":NaN"), "/frames/0/timestamp",
       "invalid JSON"},
      {"nul_byte.json", replaced(first_class, std::string("\"class\":\"ta") + '\0' + "ble\""), "/objects/0/class",
       "invalid JSON"},
      {"huge_string.json", replaced("\"dataset\":\"test\"", "\"dataset\":\"" + std::string(1100000, 'x') + "\""),
       "/dataset", "string longer than 1048576 bytes"},
      {"array.json", "[1, 2]", "", "unknown scene format"},
      {"empty.json", "", "/", "invalid JSON"},
      // The reader refuses the whole document, so the file's other scene does not load either.
      {"vsibench_1e400.json", [&] {
         std::string out = vsibench_text;
         const size_t at = out.find("123.25");
         EXPECT_NE(at, std::string::npos);
         return at == std::string::npos ? out : out.replace(at, 6, "1e400");
       }(),
       "/scene0999_00/room_size", "number is not finite"},
  };
  for (const FileCase& c : cases) {
    std::ofstream out(scenes / c.file, std::ios::binary);
    out << c.text;
  }
  write_config(dir / "graft.json", json::object());
  ServerProcess server({GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes",
                        scenes.string(), "--port", "0"},
                       dir / "server.log");
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(client)) << server.log();
  const Reply list = get(client, "/v1/scenes");
  ASSERT_EQ(list.status, 200) << list.raw;
  ASSERT_EQ(list.body["scenes"].size(), 1u) << list.raw.substr(0, 2000);
  EXPECT_EQ(list.body["scenes"][0]["id"], "test_apartment");
  ASSERT_EQ(list.body["failed"].size(), cases.size()) << list.raw.substr(0, 2000);
  for (const FileCase& c : cases) {
    SCOPED_TRACE(c.file);
    const json* found = nullptr;
    for (const json& f : list.body["failed"])
      if (f["file"].get<std::string>().find(c.file) != std::string::npos) found = &f;
    ASSERT_NE(found, nullptr) << list.raw.substr(0, 2000);
    EXPECT_EQ((*found)["json_path"], c.json_path);
    EXPECT_NE((*found)["problem"].get<std::string>().find(c.problem), std::string::npos) << found->dump();
    EXPECT_LT(found->dump().size(), 2000u) << "a failure never echoes the file back";
  }
  EXPECT_EQ(get(client, "/health").status, 200);
  EXPECT_EQ(get(client, "/v1/scenes/test_apartment").status, 200);
}

}  // namespace
}  // namespace graft::testing
