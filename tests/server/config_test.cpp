// The config loader and command line, in process.
#include <gtest/gtest.h>

#include <fstream>

#include "config.h"
#include "scene_store_redis.h"
#include "fixtures.h"
#include "scene/scene.h"

namespace graft::server {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json project_config() {
  std::ifstream in(GRAFT_CONFIG_FILE);
  return json::parse(in);
}

// The message of the graft::Error that parsing `patch` over the project's
// config throws, or "" when it parses.
std::string problem_with(const json& patch) {
  json config = project_config();
  config.merge_patch(patch);
  try {
    parse_config(config, "/etc/graft/test.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
    return e.what();
  }
  return "";
}

TEST(Config, ProjectConfigHasThePaperDefaults) {
  const Config c = load_config(GRAFT_CONFIG_FILE);
  EXPECT_EQ(c.connection.host, "127.0.0.1");
  EXPECT_GT(c.connection.threads, 0);
  EXPECT_TRUE(c.scene_loading.scenes.empty());  // the bundled sample
  EXPECT_EQ(c.ego.d_min, 0.5);
  EXPECT_EQ(c.ego.d_max, 4.0);
  EXPECT_EQ(c.ego.cos_tau, 0.5);
  EXPECT_EQ(c.ego.min_corners, 2);
  EXPECT_EQ(c.ego.dedup_window, 15);
  EXPECT_EQ(c.ego.visibility_threshold, 0.0);
  EXPECT_EQ(c.ego.k, 2);
  EXPECT_EQ(c.bev.canvas.width, 640);
  EXPECT_EQ(c.bev.canvas.height, 480);
  EXPECT_EQ(c.bev.limits.max_width, 2048);
  EXPECT_EQ(c.bev.limits.max_height, 2048);
  EXPECT_EQ(c.answer.max_k, 32);
  EXPECT_EQ(c.answer.video_frames, 8);
  EXPECT_EQ(c.model.client.connect_timeout_s, 2);
  EXPECT_EQ(c.model.client.max_reply_bytes, 16u << 20);
  EXPECT_EQ(c.model.client.api_key_env, "GRAFT_MODEL_API_KEY");
  EXPECT_EQ(c.model.client.dialect, "openai");
  EXPECT_EQ(c.model.client.context_tokens, 0);
}

// The served vocabulary must match the one the tools are tested with.
TEST(Config, SynonymsMatchTheLibraryDefaults) {
  const Config c = load_config(GRAFT_CONFIG_FILE);
  EXPECT_EQ(scene::ClassVocabulary(c.scene_loading.synonyms).synonyms(),
            scene::ClassVocabulary::with_default_synonyms().synonyms());
}

// Model calls get workers of their own beside server.threads, in flight and queued.
TEST(Config, WorkerPoolHoldsEveryModelCallBesideTheThreads) {
  Config c = load_config(GRAFT_CONFIG_FILE);
  c.connection.threads = 10;
  c.model.max_concurrent = 3;
  c.model.max_queue = 5;
  EXPECT_EQ(worker_pool_size(c), 18u);
}

TEST(Config, EveryProblemNamesFileAndPath) {
  EXPECT_EQ(problem_with(json::object()), "");
  EXPECT_EQ(problem_with({{"server", {{"threads", 0}}}}),
            "config /etc/graft/test.json: /server/threads: must be an integer in [1, 4096], got 0");
  EXPECT_NE(problem_with({{"server", {{"port", "80"}}}}).find("/server/port: must be an integer in [0, 65535], got string"),
            std::string::npos);
  EXPECT_NE(problem_with({{"server", {{"host", nullptr}}}}).find("/server/host: is required"),
            std::string::npos);  // merge_patch with null removes the key
  EXPECT_NE(problem_with({{"server", {{"access_log", 1}}}}).find("/server/access_log: must be true or false"),
            std::string::npos);
  EXPECT_NE(problem_with({{"colour", "blue"}}).find("/colour: unknown field"), std::string::npos);
  // The ego module checks its own parameters; the message still names the setting.
  const std::string d_max = problem_with({{"ego", {{"d_max", 0.4}}}});
  EXPECT_NE(d_max.find("/ego/d_max: "), std::string::npos) << d_max;
  EXPECT_NE(d_max.find("greater than d_min"), std::string::npos) << d_max;
  EXPECT_NE(problem_with({{"ego", {{"cos_tau", 1.5}}}}).find("/ego/cos_tau"), std::string::npos);
  EXPECT_NE(problem_with({{"ego", {{"min_corners", 9}}}}).find("/ego/min_corners"),
            std::string::npos);
  EXPECT_NE(problem_with({{"ego", {{"k", "2"}}}}).find("/ego/k"), std::string::npos);
  EXPECT_NE(problem_with({{"ego", {{"k", nullptr}}}}).find("/ego/k: is required"), std::string::npos);
  EXPECT_NE(problem_with({{"ego", {{"kk", 2}}}}).find("/ego/kk: unknown field"),
            std::string::npos);
  EXPECT_NE(problem_with({{"bev", {{"width", 5000}}}}).find("/bev/width: must be an integer in [1, 2048]"),
            std::string::npos);
  // So do the BEV and the orchestrator.
  EXPECT_NE(problem_with({{"bev", {{"max_widht", 5000}}}}).find("/bev/max_widht: unknown field"), std::string::npos);
  EXPECT_NE(problem_with({{"bev", {{"height", nullptr}}}}).find("/bev/height: is required"), std::string::npos);
  EXPECT_EQ(problem_with({{"answer", {{"video_frames", 40}}}}),
            "config /etc/graft/test.json: /answer/video_frames: must be an integer in [1, 32], got 40");
  EXPECT_NE(problem_with({{"answer", {{"max_k", 0}}}}).find("/answer/max_k: must be an integer in [1, 1000]"),
            std::string::npos);
  EXPECT_NE(problem_with({{"answer", {{"max_k", nullptr}}}}).find("/answer/max_k: is required"), std::string::npos);
  EXPECT_NE(problem_with({{"model", {{"connect_timeout_s", 0}}}}).find("/model/connect_timeout_s"),
            std::string::npos);
  EXPECT_NE(problem_with({{"model", {{"backoff_max_s", -1}}}}).find("/model/backoff_max_s"), std::string::npos);
  EXPECT_NE(problem_with({{"model", {{"max_reply_bytes", 10}}}}).find("/model/max_reply_bytes"),
            std::string::npos);
  EXPECT_NE(problem_with({{"model", {{"base_url", "localhost:8000"}}}}).find("/model/base_url"),
            std::string::npos);
  EXPECT_EQ(problem_with({{"model", {{"dialect", "tgi"}}}}),
            "config /etc/graft/test.json: /model/dialect: must be one of openai, openai-reasoning, vllm, llama.cpp, "
            "ollama, got 'tgi'");
  EXPECT_NE(problem_with({{"model", {{"context_tokens", -1}}}}).find("/model/context_tokens"), std::string::npos);
  EXPECT_NE(problem_with({{"synonyms", {{"tv", 3}}}}).find("/synonyms/tv"), std::string::npos);
  EXPECT_NE(problem_with({{"scenes", {"a", ""}}}).find("/scenes/1"), std::string::npos);
  EXPECT_NE(problem_with({{"model", "x"}}).find("/model: must be an object"), std::string::npos);
}

TEST(Config, TheSharedSceneStoreIsCheckedWithTheConfig) {
  const json redis = {{"store", "redis"}, {"max_scene_bytes", 1 << 20}};
  EXPECT_EQ(problem_with({{"live", redis}}), "");
  EXPECT_NE(problem_with({{"live", {{"store", "memcached"}}}}).find("/live/store: must be \"local\" or \"redis\""),
            std::string::npos);
  json with_password = redis;
  with_password["redis_url"] = "redis://graft:secret@redis:6379/0";
  EXPECT_NE(problem_with({{"live", with_password}}).find("live.redis_password_env"), std::string::npos);
  json tls = redis;
  tls["redis_url"] = "rediss://redis:6380";
  EXPECT_NE(problem_with({{"live", tls}}).find("TLS"), std::string::npos);
  json bad_port = redis;
  bad_port["redis_url"] = "redis://redis:99999/0";
  EXPECT_NE(problem_with({{"live", bad_port}}).find("/live/redis_url"), std::string::npos);
  // Redis's largest value bounds a scene.
  EXPECT_NE(problem_with({{"live", {{"store", "redis"}}}}).find("/live/max_scene_bytes: must be at most 536870912"),
            std::string::npos);
  EXPECT_NE(problem_with({{"live", {{"resync_s", 0}}}}).find("/live/resync_s"), std::string::npos);

  const RedisStoreSettings parsed = RedisStoreSettings::from_url("redis://fleet@10.0.0.7:6380/3");
  EXPECT_EQ(parsed.host, "10.0.0.7");
  EXPECT_EQ(parsed.port, 6380);
  EXPECT_EQ(parsed.db, 3);
  EXPECT_EQ(parsed.username, "fleet");
  EXPECT_EQ(RedisStoreSettings::from_url("redis://redis").port, 6379);
}

// What one key's range cannot say: settings that contradict each other.
TEST(Config, SettingsThatContradictEachOtherAreRefusedNamingBoth) {
  const std::string attempt = problem_with({{"model", {{"timeout_s", 1}, {"attempt_timeout_s", 25}}}});
  EXPECT_NE(attempt.find("/model/attempt_timeout_s: must be at most model.timeout_s (1"), std::string::npos) << attempt;
  EXPECT_EQ(problem_with({{"model", {{"timeout_s", 25}, {"attempt_timeout_s", 25}}}}), "");

  const fs::path dir = graft::testing::make_temp_dir("config_data_dir");
  std::ofstream(dir / "a_file") << "x";
  const std::string file = problem_with({{"live", {{"data_dir", (dir / "a_file").string()}}}});
  EXPECT_NE(file.find("/live/data_dir: '" + (dir / "a_file").string() + "' is not a folder"), std::string::npos) << file;
  const std::string under = problem_with({{"live", {{"data_dir", (dir / "a_file" / "scenes").string()}}}});
  EXPECT_NE(under.find("/live/data_dir: "), std::string::npos) << under;
  EXPECT_NE(under.find("which is not a folder"), std::string::npos) << under;
  EXPECT_EQ(problem_with({{"live", {{"data_dir", (dir / "not_yet" / "scenes").string()}}}}), "")
      << "a folder that can be created is fine";
  EXPECT_EQ(problem_with({{"live", {{"data_dir", dir.string()}}}}), "");

}

// Three components read "live"; with two mistakes in it, the one named is
// the one the section's key order names first, whoever reads which key.
TEST(Config, LiveNamesTheFirstOfTwoProblemsInItsKeyOrder) {
  const fs::path dir = graft::testing::make_temp_dir("config_live_order");
  std::ofstream(dir / "a_file") << "x";
  const std::string not_a_folder = (dir / "a_file").string();
  const auto named = [](const json& live) {
    const std::string problem = problem_with({{"live", live}});
    const auto at = problem.find("/live/");
    return at == std::string::npos ? problem : problem.substr(at, problem.find(':', at) - at);
  };
  // The data folder is looked at only once every key of the section is good.
  EXPECT_EQ(named({{"data_dir", not_a_folder}, {"max_scene_bytes", 5}}), "/live/max_scene_bytes");
  EXPECT_EQ(named({{"data_dir", not_a_folder}, {"malloc_arena_max", -1}}), "/live/malloc_arena_max");
  EXPECT_EQ(named({{"data_dir", not_a_folder}, {"colour", "blue"}}), "/live/colour");
  EXPECT_EQ(named({{"data_dir", not_a_folder}}), "/live/data_dir");
  // The store's keys before the allocator's.
  EXPECT_EQ(named({{"malloc_arena_max", -1}, {"store", "memcached"}}), "/live/store");
  EXPECT_EQ(named({{"malloc_arena_max", 2000}, {"resync_s", 0}}), "/live/resync_s");
  // Redis's largest value right after the store's URL, before its other keys.
  const json huge = {{"store", "redis"}, {"max_scene_bytes", 1LL << 40}};
  json with_password = huge;
  with_password["redis_password_env"] = 5;
  EXPECT_EQ(named(with_password), "/live/max_scene_bytes");
  json bad_url = huge;
  bad_url["redis_url"] = "http://redis";
  EXPECT_EQ(named(bad_url), "/live/redis_url");
}

TEST(Config, UnreadableOrInvalidFileIsNamed) {
  const fs::path dir = testing::make_temp_dir("config");
  try {
    load_config(dir / "absent.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json"), std::string::npos);
  }
  std::ofstream(dir / "bad.json") << "{\"server\": ";
  try {
    load_config(dir / "bad.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /server: invalid JSON"), std::string::npos)
        << e.what();
  }
}

TEST(Config, JsonLimitsPerOrigin) {
  const Config c = load_config(GRAFT_CONFIG_FILE);
  EXPECT_EQ(c.limits.request_json.max_depth, 64);
  EXPECT_EQ(c.limits.request_json.max_string_bytes, 65536u);
  EXPECT_EQ(c.limits.model_json.max_depth, 64);
  EXPECT_EQ(c.limits.scene_json.max_array_items, 1000000u);
  EXPECT_NE(problem_with({{"limits", {{"request_json", {{"max_depth", 1}}}}}})
                .find("/limits/request_json/max_depth: must be an integer in [2, 100000], got 1"),
            std::string::npos);
  EXPECT_NE(problem_with({{"limits", {{"scene_json", {{"max_string_bytes", nullptr}}}}}})
                .find("/limits/scene_json/max_string_bytes: is required"),
            std::string::npos);
  EXPECT_NE(problem_with({{"limits", {{"model_json", {{"depth", 3}}}}}}).find("/limits/model_json/depth: unknown field"),
            std::string::npos);
}

// The config file goes through the one reader too: a hostile file is a message, not a crash.
TEST(Config, HostileFilesAreRefusedWithThePointer) {
  const fs::path dir = testing::make_temp_dir("config_hostile");
  auto message_for = [&dir](const std::string& text) {
    std::ofstream(dir / "hostile.json") << text;
    try {
      load_config(dir / "hostile.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  const std::string deep = message_for("{\"server\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  EXPECT_NE(deep.find("hostile.json: /server/0/0"), std::string::npos) << deep.substr(0, 300);
  EXPECT_NE(deep.find("nested deeper than 64 levels"), std::string::npos);
  EXPECT_NE(message_for("{\"server\": {\"port\": 1e400}}").find("/server/port: number is not finite"),
            std::string::npos);
  json config = project_config();
  config["server"]["port"] = 4294967376ULL;  // 80 + 2^32: refused, not narrowed to 80
  EXPECT_NE(message_for(config.dump()).find("/server/port: must be an integer in [0, 65535], got 4294967376"),
            std::string::npos);
}

TEST(Config, RelativeScenePathsFollowTheConfigFile) {
  json config = project_config();
  config["scenes"] = {"scenes/a.json", "/abs/b"};
  const Config c = parse_config(config, "/etc/graft/graft.json");
  ASSERT_EQ(c.scene_loading.scenes.size(), 2u);
  EXPECT_EQ(c.scene_loading.scenes[0], fs::path("/etc/graft/scenes/a.json"));
  EXPECT_EQ(c.scene_loading.scenes[1], fs::path("/abs/b"));
}

TEST(CommandLineArgs, ParsesEveryFlag) {
  const char* argv[] = {"graft-server", "--config", "c.json", "--scenes", "a", "b/",
                        "--host",       "0.0.0.0",  "--port", "9000"};
  const CommandLine cl = parse_command_line(10, argv);
  EXPECT_EQ(cl.config_file, fs::path("c.json"));
  EXPECT_EQ(cl.scenes, (std::vector<fs::path>{"a", "b/"}));
  EXPECT_EQ(cl.host, "0.0.0.0");
  EXPECT_EQ(cl.port, 9000);
}

TEST(CommandLineArgs, RefusesBadArguments) {
  const char* port[] = {"graft-server", "--port", "99999"};
  EXPECT_THROW(parse_command_line(3, port), Error);
  const char* trailing[] = {"graft-server", "--port", "80x"};
  EXPECT_THROW(parse_command_line(3, trailing), Error);
  const char* missing[] = {"graft-server", "--host"};
  EXPECT_THROW(parse_command_line(2, missing), Error);
  const char* no_scenes[] = {"graft-server", "--scenes", "--port", "1"};
  EXPECT_THROW(parse_command_line(4, no_scenes), Error);
  const char* unknown[] = {"graft-server", "serve"};
  EXPECT_THROW(parse_command_line(2, unknown), Error);
}

TEST(CommandLineArgs, OverridesConfigAndFallsBackToSample) {
  CommandLine cl;
  Config c = resolve_config(cl, GRAFT_CONFIG_FILE, "/sample");
  EXPECT_EQ(c.scene_loading.scenes, (std::vector<fs::path>{"/sample"}));
  cl.scenes = {"x.json"};
  cl.host = "0.0.0.0";
  cl.port = 0;
  c = resolve_config(cl, GRAFT_CONFIG_FILE, "/sample");
  EXPECT_EQ(c.scene_loading.scenes, (std::vector<fs::path>{"x.json"}));
  EXPECT_EQ(c.connection.host, "0.0.0.0");
  EXPECT_EQ(c.connection.port, 0);
}

}  // namespace
}  // namespace graft::server
