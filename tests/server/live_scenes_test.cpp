// Live scenes against the real binary: PUT/DELETE of scenes (JSON and tar),
// versions on every scene reply, ownership, If-Match, admin keys checked
// before an upload is read, reloads by POST and by SIGHUP, and a thousand
// replacements while clients hammer the scene.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "fixtures.h"
#include "http_helpers.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kAdminKey = "live-admin-key-1";
const httplib::Headers kAdmin = {{"Authorization", "Bearer " + kAdminKey}};

struct Live {
  fs::path dir;
  std::unique_ptr<ServerProcess> server;
  std::unique_ptr<httplib::Client> client;
};

// A server whose config has one admin key (unless `admin` is false) and its
// data directory in the test's folder (unless `patch` names one); `scenes`
// are its configured paths.
Live start_live(const std::string& name, const fs::path& scenes, json patch = json::object(), bool admin = true) {
  Live live;
  live.dir = make_temp_dir(name);
  std::ofstream(live.dir / "admin.keys") << kAdminKey << "\n";
  json server = {{"admin_keys_file", admin ? (live.dir / "admin.keys").string() : ""}};
  if (patch.contains("server")) server.update(patch["server"]);
  patch["server"] = server;
  if (!patch.contains("live")) patch["live"] = json::object();
  if (!patch["live"].contains("data_dir")) patch["live"]["data_dir"] = (live.dir / "data").string();
  write_config(live.dir / "graft.json", patch);
  live.server = start_ready_server(live.dir / "graft.json", scenes, live.dir);
  live.client = std::make_unique<httplib::Client>("127.0.0.1", live.server->port());
  live.client->set_read_timeout(30, 0);
  return live;
}

fs::path scene_folder(const std::string& name) {
  const fs::path dir = make_temp_dir(name);
  write_scene_folder(dir);
  return dir;
}

Reply put(httplib::Client& client, const std::string& path, const std::string& body,
          httplib::Headers headers = kAdmin, const char* type = "application/json") {
  return to_reply(client.Put(path.c_str(), headers, body, type));
}

Reply del(httplib::Client& client, const std::string& path, httplib::Headers headers = kAdmin) {
  return to_reply(client.Delete(path.c_str(), headers));
}

json moved_sofa(json scene, double dy) {
  for (auto& object : scene["objects"]) {
    if (object["id"] == "sofa_1") object["box"]["center"][1] = object["box"]["center"][1].get<double>() + dy;
  }
  return scene;
}

std::string hash_of(const std::string& version) { return version.substr(version.find('-') + 1); }
long counter_of(const std::string& version) { return std::stol(version.substr(0, version.find('-'))); }

json without_version(json body) {
  body.erase("scene_version");
  return body;
}

const json kDistance = {{"class_a", "table"}, {"class_b", "sofa"}};
const json kDirection = {{"standing", "table"}, {"facing", "sofa"}, {"target", "stove"}, {"classes", {"stove"}}};

TEST(LiveScenes, PutCreatesThenReplacesAndEveryReplyCarriesTheVersion) {
  Live live = start_live("live_put", scene_folder("live_put_scenes"));
  httplib::Client& c = *live.client;
  const Reply created = put(c, "/v1/scenes/kitchen", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  EXPECT_EQ(created.body["owner"], "api");
  EXPECT_EQ(created.body["objects"], 7);
  const std::string v1 = created.body["scene_version"];
  EXPECT_TRUE(std::regex_match(v1, std::regex("1-[0-9a-f]{16}"))) << v1;

  // The path names the scene, whatever the document calls it.
  const auto tool = c.Post("/v1/scenes/kitchen/tools/distance", kDistance.dump(), "application/json");
  ASSERT_TRUE(tool);
  ASSERT_EQ(tool->status, 200) << tool->body;
  EXPECT_EQ(tool->get_header_value("X-Graft-Scene-Version"), v1);
  EXPECT_EQ(json::parse(tool->body)["scene_version"], v1);
  const double before = json::parse(tool->body)["result"]["distance"];
  const auto png = c.Post("/v1/scenes/kitchen/bev/relative-direction", {{"Accept", "image/png"}}, kDirection.dump(),
                          "application/json");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->get_header_value("X-Graft-Scene-Version"), v1);
  const Reply detail = get(c, "/v1/scenes/kitchen");
  EXPECT_EQ(detail.body["version"], v1);

  const Reply replaced = put(c, "/v1/scenes/kitchen", moved_sofa(apartment_scene(), 0.5).dump());
  ASSERT_EQ(replaced.status, 200) << replaced.raw;
  EXPECT_FALSE(replaced.body["created"].get<bool>());
  const std::string v2 = replaced.body["scene_version"];
  EXPECT_EQ(counter_of(v2), 2);
  EXPECT_NE(hash_of(v2), hash_of(v1));
  const Reply after = post(c, "/v1/scenes/kitchen/tools/distance", kDistance);
  EXPECT_EQ(after.body["scene_version"], v2);
  EXPECT_NEAR(after.body["result"]["distance"].get<double>(), before + 0.5, 1e-9);

  // The same content again: a new version with the same hash.
  const Reply again = put(c, "/v1/scenes/kitchen", moved_sofa(apartment_scene(), 0.5).dump());
  ASSERT_EQ(again.status, 200);
  EXPECT_EQ(counter_of(again.body["scene_version"]), 3);
  EXPECT_EQ(hash_of(again.body["scene_version"]), hash_of(v2));

  const Reply list = get(c, "/v1/scenes");
  std::map<std::string, std::string> owners;
  for (const auto& s : list.body["scenes"]) owners[s["id"]] = s["owner"];
  EXPECT_EQ(owners["kitchen"], "api");
  EXPECT_EQ(owners["test_apartment"], "file");
}

TEST(LiveScenes, ABadUploadChangesNothingAndNamesTheFault) {
  Live live = start_live("live_bad", scene_folder("live_bad_scenes"));
  httplib::Client& c = *live.client;
  ASSERT_EQ(put(c, "/v1/scenes/kitchen", apartment_scene().dump()).status, 201);
  const Reply good = post(c, "/v1/scenes/kitchen/tools/distance", kDistance);

  json broken = moved_sofa(apartment_scene(), 0.5);
  broken["objects"][1]["box"]["extents"][1] = -0.9;
  const Reply refused = put(c, "/v1/scenes/kitchen", broken.dump());
  expect_error(refused, 400, "invalid_request_error", "/objects/1/box/extents/1");
  EXPECT_EQ(refused.body["error"]["details"]["field"], "/objects/1/box/extents/1");
  EXPECT_EQ(refused.body["error"]["details"]["file"], "kitchen.json");
  EXPECT_EQ(refused.raw.find(live.dir.string()), std::string::npos) << "the reply shows a server folder: " << refused.raw;

  expect_error(put(c, "/v1/scenes/kitchen", "{\"objects\": [1, 2,"), 400, "invalid_request_error", "kitchen.json");
  expect_error(put(c, "/v1/scenes/kitchen", vsibench_meta().dump()), 400, "invalid_request_error",
               "the document holds 2 scenes");
  expect_error(put(c, "/v1/scenes/..hidden", apartment_scene().dump()), 400, "invalid_request_error", "scene id");
  expect_error(put(c, "/v1/scenes/kitchen", "", kAdmin), 400, "invalid_request_error", "needs the scene document");

  const Reply still = post(c, "/v1/scenes/kitchen/tools/distance", kDistance);
  EXPECT_EQ(still.body, good.body);
  // Only the served version's folder is left in the data directory.
  size_t folders = 0;
  for (const auto& entry : fs::directory_iterator(live.dir / "data" / "kitchen")) folders += entry.is_directory();
  EXPECT_EQ(folders, 1u);
}

TEST(LiveScenes, FolderFormatsTravelAsTarAndServeTheirImages) {
  Live live = start_live("live_tar", scene_folder("live_tar_scenes"));
  httplib::Client& c = *live.client;
  const fs::path upload = make_temp_dir("live_tar_upload");
  fs::create_directories(upload / "scan" / "frames");
  write_json(upload / "scan" / "scene.json", apartment_scene());
  std::ofstream(upload / "scan" / "frames" / "0.jpg", std::ios::binary) << "\xff\xd8\xff\xe0 not really a jpeg";
  const std::string archive = (upload / "scan.tar").string();
  ASSERT_EQ(std::system(("tar -cf " + archive + " -C " + (upload / "scan").string() + " scene.json frames").c_str()), 0);
  std::ifstream in(archive, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  const Reply created = put(c, "/v1/scenes/scan", bytes, kAdmin, "application/x-tar");
  ASSERT_EQ(created.status, 201) << created.raw;
  EXPECT_EQ(created.body["frames"], 2);
  const auto image = c.Get("/v1/scenes/scan/frames/0/image");
  ASSERT_TRUE(image);
  EXPECT_EQ(image->status, 200);
  EXPECT_EQ(image->body, "\xff\xd8\xff\xe0 not really a jpeg");
  EXPECT_EQ(image->get_header_value("X-Graft-Scene-Version"), created.body["scene_version"]);

  // Two scene files at the top: which one is the scene is not guessed.
  write_json(upload / "scan" / "other.json", studio_scene());
  ASSERT_EQ(std::system(("tar -cf " + archive + " -C " + (upload / "scan").string() + " scene.json other.json").c_str()), 0);
  std::ifstream in2(archive, std::ios::binary);
  const std::string two((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  expect_error(put(c, "/v1/scenes/scan", two, kAdmin, "application/x-tar"), 400, "invalid_request_error",
               "exactly one scene file");
  expect_error(put(c, "/v1/scenes/scan", "not a tar archive at all", kAdmin, "application/x-tar"), 400,
               "invalid_request_error", "");
  // A text format names the line at fault.
  fs::create_directories(upload / "house");
  std::ofstream(upload / "house" / "scan.house") << "ASCII 1.1\nQ 1 2 3\n";
  ASSERT_EQ(std::system(("tar -cf " + archive + " -C " + (upload / "house").string() + " scan.house").c_str()), 0);
  std::ifstream in3(archive, std::ios::binary);
  const std::string house((std::istreambuf_iterator<char>(in3)), std::istreambuf_iterator<char>());
  const Reply bad_line = put(c, "/v1/scenes/scan", house, kAdmin, "application/x-tar");
  expect_error(bad_line, 400, "invalid_request_error", "scan.house line 2");
  EXPECT_EQ(bad_line.body["error"]["details"]["line"], 2);
  EXPECT_EQ(bad_line.body["error"]["details"]["file"], "scan.house");
  // JSON and tar only, and tar only on the admin routes.
  expect_error(put(c, "/v1/scenes/scan", "a=1", kAdmin, "text/plain"), 415, "unsupported_media_type_error",
               "application/x-tar");
  expect_error(to_reply(c.Post("/v1/scenes/scan/tools/count", bytes, "application/x-tar")), 415,
               "unsupported_media_type_error", "must be JSON");
  // ... and there only where the catalog says the body may be an archive:
  // not on the admin reload, which takes no archive.
  expect_error(to_reply(c.Post("/v1/admin/reload", kAdmin, bytes, "application/x-tar")), 415,
               "unsupported_media_type_error", "must be JSON");
  EXPECT_EQ(get(c, "/v1/scenes/scan").body["version"], created.body["scene_version"]);
}

// The bytes of a tar archive of `names` (space-separated) in `folder`, as GNU tar writes it.
std::string tar_of(const fs::path& folder, const std::string& names) {
  const fs::path archive = folder.parent_path() / (folder.filename().string() + ".tar");
  EXPECT_EQ(std::system(("tar -cf " + archive.string() + " -C " + folder.string() + " " + names).c_str()), 0);
  std::ifstream in(archive, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// An admin key is no way to read the host's files: every path an upload
// names stays inside the upload, the refusal names the field, and no reply
// shows a byte of a file outside it or a server path.
TEST(LiveScenes, AnUploadReadsNothingOutsideItsFolder) {
  Live live = start_live("live_confined", scene_folder("live_confined_scenes"));
  httplib::Client& c = *live.client;
  const fs::path host = make_temp_dir("live_confined_host");  // files an attacker would like to read
  write_json(host / "meta.json", vsibench_meta());
  std::ofstream(host / "secret.jpg") << "SECRET-HOST-BYTES";
  const auto expect_confined = [&](const Reply& reply, const std::string& field, const std::string& what) {
    expect_error(reply, 400, "invalid_request_error", "");
    EXPECT_EQ(reply.body["error"]["details"]["field"], field) << what << ": " << reply.raw;
    for (const std::string& leak : {live.dir.string(), host.string(), std::string("SECRET"), std::string("last read"),
                                   std::string("root:")})
      EXPECT_EQ(reply.raw.find(leak), std::string::npos) << what << " shows '" << leak << "': " << reply.raw;
  };

  const std::string climb = "../../../../../../../../../.." + host.string();
  for (const std::string& path : {std::string("/proc/self/environ"), std::string("/etc/passwd"), host.string() + "/meta.json",
                                  climb + "/meta.json"}) {
    const json manifest = {{"format", "graft.manifest/1"}, {"scenes", {path}}};
    const Reply refused = put(c, "/v1/scenes/esc4", manifest.dump());
    expect_confined(refused, "/scenes/0", path);
    EXPECT_EQ(refused.raw.find("scene0999_00"), std::string::npos) << "a host file's scene ids: " << refused.raw;
  }

  // A tar whose manifest points a frames folder at the host.
  const fs::path upload = make_temp_dir("live_confined_upload");
  fs::create_directories(upload / "scan" / "m");
  write_json(upload / "scan" / "m" / "meta.json", vsibench_meta());
  for (const std::string& folder : {host.string(), climb, std::string("m/../../..")}) {
    write_json(upload / "scan" / "manifest.json",
               {{"format", "graft.manifest/1"}, {"scenes", {"m/meta.json"}}, {"frames", {{"scene0999_00", folder}}}});
    expect_confined(put(c, "/v1/scenes/esc5", tar_of(upload / "scan", "manifest.json m"), kAdmin, "application/x-tar"),
                    "/frames/scene0999_00", folder);
  }
  // Symbolic links inside the archive, to a folder or a file of the host, are refused as entries.
  fs::create_directories(upload / "linked");
  write_json(upload / "linked" / "scene.json", apartment_scene());
  fs::create_directory_symlink(host, upload / "linked" / "frames");
  fs::create_symlink(host / "secret.jpg", upload / "linked" / "0.jpg");
  for (const std::string link : {"frames", "0.jpg"}) {
    const Reply refused = put(c, "/v1/scenes/esc6", tar_of(upload / "linked", "scene.json " + link), kAdmin,
                              "application/x-tar");
    expect_error(refused, 400, "invalid_request_error", "is a symbolic link");
    EXPECT_EQ(refused.raw.find(host.string()), std::string::npos) << refused.raw;
  }
  // A frame image outside the folder, in a plain JSON scene.
  json scene = apartment_scene();
  scene["frames"][0]["image"] = host.string() + "/secret.jpg";
  expect_confined(put(c, "/v1/scenes/esc7", scene.dump()), "/frames/0/image", "absolute image");
  scene["frames"][0]["image"] = climb + "/secret.jpg";
  expect_confined(put(c, "/v1/scenes/esc7", scene.dump()), "/frames/0/image", "climbing image");

  // A name the file system cannot hold is the sender's 400, never a 500 with a path.
  fs::create_directories(upload / "long");
  write_json(upload / "long" / "scene.json", apartment_scene());
  std::ofstream(upload / "long" / std::string(250, 'b')) << "x";
  EXPECT_EQ(put(c, "/v1/scenes/esc8", tar_of(upload / "long", "scene.json " + std::string(250, 'b')), kAdmin,
                "application/x-tar").status, 201) << "250 bytes fit";
  // GNU tar renames it on the way into the archive (a long-name record): 300 bytes.
  ASSERT_EQ(std::system(("tar -cf " + (upload / "too_long.tar").string() + " -C " + (upload / "long").string() +
                         " --transform='s,^b*$," + std::string(300, 'c') + ",' scene.json " + std::string(250, 'b')).c_str()), 0);
  std::ifstream too_long_in(upload / "too_long.tar", std::ios::binary);
  const std::string too_long((std::istreambuf_iterator<char>(too_long_in)), std::istreambuf_iterator<char>());
  ASSERT_NE(too_long.find(std::string(300, 'c')), std::string::npos);
  const Reply refused_name = put(c, "/v1/scenes/esc9", too_long, kAdmin, "application/x-tar");
  expect_error(refused_name, 400, "invalid_request_error", "at most 255 are accepted");
  EXPECT_EQ(refused_name.raw.find(live.dir.string()), std::string::npos) << refused_name.raw;

  // Nothing was published but the one good upload, and the server still serves.
  EXPECT_EQ(get(c, "/v1/scenes/esc4").status, 404);
  EXPECT_EQ(get(c, "/v1/scenes/esc5").status, 404);
  EXPECT_EQ(to_reply(c.Get("/v1/scenes/esc5/frames/0/image")).status, 404);
  EXPECT_EQ(get(c, "/v1/scenes/esc8").status, 200);
}

// A data directory without room: 507, nothing published, nothing left behind.
TEST(LiveScenes, AFullDiskIsInsufficientStorage) {
  const fs::path disk = make_temp_dir("live_full_disk") / "disk";
  fs::create_directories(disk);
  if (std::system(("mount -t tmpfs -o size=256k tmpfs " + disk.string() + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root or CAP_SYS_ADMIN)";
  struct Unmount {
    fs::path path;
    ~Unmount() { std::system(("umount -l " + path.string()).c_str()); }
  } unmount{disk};
  Live live = start_live("live_full", scene_folder("live_full_scenes"), {{"live", {{"data_dir", disk.string()}}}});
  httplib::Client& c = *live.client;
  const fs::path upload = make_temp_dir("live_full_upload");
  fs::create_directories(upload / "scan");
  write_json(upload / "scan" / "scene.json", apartment_scene());
  std::ofstream(upload / "scan" / "big.bin", std::ios::binary) << std::string(600 * 1024, 'z');
  const Reply full = put(c, "/v1/scenes/big", tar_of(upload / "scan", "scene.json big.bin"), kAdmin, "application/x-tar");
  expect_error(full, 507, "insufficient_storage_error", "no room");
  EXPECT_EQ(full.raw.find(disk.string()), std::string::npos) << full.raw;
  EXPECT_EQ(get(c, "/v1/scenes/big").status, 404);
  EXPECT_EQ(put(c, "/v1/scenes/small", apartment_scene().dump()).status, 201) << "the space was given back";
}

TEST(LiveScenes, FileScenesNeedTakeOverAndIfMatchGuardsWrites) {
  Live live = start_live("live_owner", scene_folder("live_owner_scenes"));
  httplib::Client& c = *live.client;
  const std::string file_version = get(c, "/v1/scenes/test_apartment").body["version"];
  expect_error(put(c, "/v1/scenes/test_apartment", apartment_scene().dump()), 409, "conflict_error", "take_over=true");
  expect_error(del(c, "/v1/scenes/test_apartment"), 409, "conflict_error", "belongs to its file");
  expect_error(put(c, "/v1/scenes/test_apartment?take_over=maybe", apartment_scene().dump()), 400,
               "invalid_request_error", "take_over");

  httplib::Headers stale = kAdmin;
  stale.emplace("If-Match", "1-0000000000000000");
  const Reply precondition = put(c, "/v1/scenes/test_apartment?take_over=true", apartment_scene().dump(), stale);
  expect_error(precondition, 412, "precondition_failed_error", "is at version " + file_version);
  EXPECT_EQ(precondition.body["error"]["details"]["scene_version"], file_version);

  httplib::Headers current = kAdmin;
  current.emplace("If-Match", "\"" + file_version + "\"");
  const Reply taken = put(c, "/v1/scenes/test_apartment?take_over=true", moved_sofa(apartment_scene(), 1).dump(), current);
  ASSERT_EQ(taken.status, 200) << taken.raw;
  EXPECT_EQ(counter_of(taken.body["scene_version"]), 2);
  // Now the API's: a reload leaves it alone, and DELETE needs no take-over.
  const Reply reload = to_reply(c.Post("/v1/admin/reload", kAdmin, "", "application/json"));
  ASSERT_EQ(reload.status, 200) << reload.raw;
  EXPECT_EQ(reload.body["skipped"], json::array({"test_apartment"}));
  EXPECT_EQ(get(c, "/v1/scenes/test_apartment").body["version"], taken.body["scene_version"]);
  const Reply deleted = del(c, "/v1/scenes/test_apartment");
  ASSERT_EQ(deleted.status, 200);
  EXPECT_EQ(deleted.body["scene_version"], taken.body["scene_version"]);
  expect_error(get(c, "/v1/scenes/test_apartment"), 404, "not_found_error", "test_apartment");
  expect_error(del(c, "/v1/scenes/test_apartment"), 404, "not_found_error", "test_apartment");
  // A taken-over id stays the API's: the file does not bring it back.
  to_reply(c.Post("/v1/admin/reload", kAdmin, "", "application/json"));
  expect_error(get(c, "/v1/scenes/test_apartment"), 404, "not_found_error", "test_apartment");
  // Counters continue after a delete: versions never repeat.
  const Reply back = put(c, "/v1/scenes/test_apartment", apartment_scene().dump());
  ASSERT_EQ(back.status, 201);
  EXPECT_EQ(counter_of(back.body["scene_version"]), 3);
}

TEST(LiveScenes, WritesNeedAnAdminKeyCheckedBeforeTheBody) {
  {
    Live closed = start_live("live_closed", scene_folder("live_closed_scenes"), json::object(), /*admin=*/false);
    expect_error(put(*closed.client, "/v1/scenes/kitchen", apartment_scene().dump()), 403, "permission_error",
                 "server.admin_keys_env");
    expect_error(to_reply(closed.client->Post("/v1/admin/reload", kAdmin, "", "application/json")), 403,
                 "permission_error", "no admin keys");
  }
  Live live = start_live("live_keys", scene_folder("live_keys_scenes"),
                         {{"server", {{"admin_body_limit_bytes", 200000}}}, {"live", {{"max_scene_bytes", 1024}}}});
  httplib::Client& c = *live.client;
  expect_error(put(c, "/v1/scenes/kitchen", apartment_scene().dump(), {}), 401, "authentication_error", "admin key");
  expect_error(put(c, "/v1/scenes/kitchen", apartment_scene().dump(), {{"Authorization", "Bearer nope"}}), 401,
               "authentication_error", "admin key is not valid");

  // A 5 GB upload without a key is refused from its head: nothing of it is read.
  const std::string head = raw_exchange(live.server->port(),
                                        "PUT /v1/scenes/kitchen HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                        "Content-Type: application/json\r\nContent-Length: 5000000000\r\n\r\n{",
                                        10);
  EXPECT_EQ(head.rfind("HTTP/1.1 401", 0), 0u) << head;

  // With the key, the admin limit applies, not server.body_limit_bytes.
  const std::string big = "{\"pad\": \"" + std::string(300000, 'a') + "\"}";
  expect_error(put(c, "/v1/scenes/kitchen", big), 413, "payload_too_large", "server.admin_body_limit_bytes");
  expect_error(put(c, "/v1/scenes/kitchen", apartment_scene().dump()), 413, "payload_too_large", "live.max_scene_bytes");
  const std::string over_api_limit = "{\"pad\": \"" + std::string(1100 * 1024, 'a') + "\"}";
  expect_error(post(c, "/v1/scenes/test_apartment/tools/count", over_api_limit), 413, "payload_too_large",
               "server.body_limit_bytes");
  const std::string log = live.server->log();
  EXPECT_EQ(log.find(kAdminKey), std::string::npos) << "the log shows the admin key";
}

Reply post_frames(httplib::Client& c, const std::string& scene, const std::string& body,
                  const char* type = "application/json") {
  return to_reply(c.Post(("/v1/scenes/" + scene + "/frames").c_str(), kAdmin, body, type));
}

TEST(LiveScenes, AppendedFramesAreANewVersionRankedLikeAWholeUpload) {
  Live live = start_live("live_frames", scene_folder("live_frames_scenes"));
  httplib::Client& c = *live.client;
  const Reply created = put(c, "/v1/scenes/stream", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  const std::string v1 = created.body["scene_version"];

  const Reply appended = post_frames(c, "stream", json{{"frames", next_frames(2, 3)}}.dump());
  ASSERT_EQ(appended.status, 200) << appended.raw;
  EXPECT_EQ(appended.body["appended"], 3);
  EXPECT_EQ(appended.body["frames"], 5);
  const std::string v2 = appended.body["scene_version"];
  EXPECT_EQ(counter_of(v2), 2);
  EXPECT_NE(hash_of(v2), hash_of(v1));
  EXPECT_EQ(get(c, "/v1/scenes/stream/frames").body["frames"].size(), 5u);

  // The same frames uploaded whole rank the same: the visible-frame sets grew
  // incrementally to what a full load computes.
  json whole = apartment_scene();
  for (const auto& frame : next_frames(2, 3)) whole["frames"].push_back(frame);
  ASSERT_EQ(put(c, "/v1/scenes/whole", whole.dump()).status, 201);
  for (const json& ask : {json{{"classes", {"sofa"}}, {"k", 5}}, json{{"classes", {"table", "stove"}}, {"k", 5}}}) {
    const Reply streamed = post(c, "/v1/scenes/stream/frames/rank", ask);
    const Reply loaded = post(c, "/v1/scenes/whole/frames/rank", ask);
    ASSERT_EQ(streamed.status, 200) << streamed.raw;
    json expected = without_version(loaded.body);
    expected["scene_id"] = "stream";
    EXPECT_EQ(without_version(streamed.body), expected);
  }
  EXPECT_EQ(post(c, "/v1/scenes/stream/frames/rank", json{{"classes", {"sofa"}}}).body["candidate_frames"], 3)
      << "the appended frames see the sofa; the first two do not";
  const Reply order = post(c, "/v1/scenes/stream/appearance-order", json{{"classes", {"sofa", "stove", "table"}}});
  json whole_order = without_version(post(c, "/v1/scenes/whole/appearance-order", json{{"classes", {"sofa", "stove", "table"}}}).body);
  whole_order["scene_id"] = "stream";
  EXPECT_EQ(without_version(order.body), whole_order);

  // Frames that do not follow the scene's are refused, naming the value; nothing changes.
  expect_error(post_frames(c, "stream", json{{"frames", next_frames(3, 1)}}.dump()), 400, "invalid_request_error",
               "/frames/0/index");
  expect_error(post_frames(c, "stream", json{{"frames", json::array()}}.dump()), 400, "invalid_request_error", "/frames");
  expect_error(post_frames(c, "stream", json{{"frames", next_frames(9, 1)}, {"extra", 1}}.dump()), 400,
               "invalid_request_error", "extra");
  expect_error(post_frames(c, "test_apartment", json{{"frames", next_frames(2, 1)}}.dump()), 409, "conflict_error",
               "belongs to its file");
  expect_error(post_frames(c, "nowhere", json{{"frames", next_frames(2, 1)}}.dump()), 404, "not_found_error", "nowhere");
  EXPECT_EQ(get(c, "/v1/scenes/stream").body["version"], v2);

  // With images: a tar of frames.json and the files it names.
  const fs::path upload = make_temp_dir("live_frames_upload");
  fs::create_directories(upload / "img");
  json frames = next_frames(5, 1);
  frames[0]["image"] = "img/5.jpg";
  write_json(upload / "frames.json", json{{"frames", frames}});
  std::ofstream(upload / "img" / "5.jpg", std::ios::binary) << "\xff\xd8 frame five";
  const std::string archive = (upload / "frames.tar").string();
  ASSERT_EQ(std::system(("tar -cf " + archive + " -C " + upload.string() + " frames.json img").c_str()), 0);
  std::ifstream in(archive, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Reply with_images = post_frames(c, "stream", bytes, "application/x-tar");
  ASSERT_EQ(with_images.status, 200) << with_images.raw;
  const auto image = c.Get("/v1/scenes/stream/frames/5/image");
  ASSERT_TRUE(image);
  EXPECT_EQ(image->status, 200);
  EXPECT_EQ(image->body, "\xff\xd8 frame five");

  frames = next_frames(6, 1);
  frames[0]["image"] = "img/6.jpg";
  write_json(upload / "frames.json", json{{"frames", frames}});
  ASSERT_EQ(std::system(("tar -cf " + archive + " -C " + upload.string() + " frames.json").c_str()), 0);
  std::ifstream in2(archive, std::ios::binary);
  const std::string missing((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  expect_error(post_frames(c, "stream", missing, "application/x-tar"), 400, "invalid_request_error", "/frames/0/image");
  EXPECT_EQ(get(c, "/v1/scenes/stream").body["frames"], 6);
}

// Waits until GET /v1/scenes satisfies `done`.
bool wait_for_scenes(httplib::Client& c, const std::function<bool(const json&)>& done) {
  for (int i = 0; i < 500; ++i) {
    const Reply list = get(c, "/v1/scenes");
    if (list.status == 200 && done(list.body)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::map<std::string, std::string> versions(const json& list) {
  std::map<std::string, std::string> out;
  for (const auto& s : list["scenes"]) out[s["id"]] = s["version"];
  return out;
}

Reply admin_reload(httplib::Client& c) { return to_reply(c.Post("/v1/admin/reload", kAdmin, "", "application/json")); }

// Two scene files in a folder of their own, served by a live server.
struct ReloadSetup {
  fs::path scenes;
  Live live;
};
ReloadSetup start_reloadable(const std::string& name, const fs::path& scenes) {
  fs::create_directories(scenes);
  write_json(scenes / "studio.json", studio_scene());
  write_json(scenes / "apartment.json", apartment_scene());
  return ReloadSetup{scenes, start_live(name, scenes)};
}

TEST(LiveScenes, ReloadSwapsChangedKeepsFailedAndDropsRemoved) {
  ReloadSetup setup = start_reloadable("live_reload", make_temp_dir("live_reload_scenes"));
  const fs::path& scenes = setup.scenes;
  Live& live = setup.live;
  httplib::Client& c = *live.client;
  const auto reload = [&] { return admin_reload(c); };
  const auto first = versions(get(c, "/v1/scenes").body);

  Reply report = reload();
  ASSERT_EQ(report.status, 200) << report.raw;
  EXPECT_EQ(report.body["unchanged"].size(), 2u);
  EXPECT_EQ(versions(get(c, "/v1/scenes").body), first);

  json studio = studio_scene();
  studio["objects"][0]["box"]["extents"][0] = 1.9;
  write_json(scenes / "studio.json", studio);
  report = reload();
  EXPECT_EQ(report.body["replaced"], json::array({"test_studio"}));
  EXPECT_EQ(report.body["unchanged"], json::array({"test_apartment"}));
  const auto second = versions(get(c, "/v1/scenes").body);
  EXPECT_EQ(counter_of(second.at("test_studio")), 2);

  std::ofstream(scenes / "apartment.json") << "{\"format\": \"graft.scene/1\", \"scene_id\": ";
  report = reload();
  EXPECT_EQ(report.body["kept"], json::array({"test_apartment"}));
  ASSERT_EQ(report.body["failed"].size(), 1u);
  EXPECT_NE(report.body["failed"][0]["file"].get<std::string>().find("apartment.json"), std::string::npos);
  EXPECT_EQ(post(c, "/v1/scenes/test_apartment/tools/count", json{{"class", "chair"}}).status, 200);
  EXPECT_EQ(get(c, "/v1/scenes").body["failed"].size(), 1u);

  // SIGHUP does the same: the removed file's scene goes.
  fs::remove(scenes / "studio.json");
  ASSERT_EQ(kill(live.server->pid(), SIGHUP), 0);
  EXPECT_TRUE(wait_for_scenes(c, [](const json& list) { return !versions(list).count("test_studio"); }))
      << live.server->log();
  EXPECT_TRUE(versions(get(c, "/v1/scenes").body).count("test_apartment"));
  EXPECT_NE(live.server->log().find("SIGHUP received: 0 added, 0 replaced, 1 removed"), std::string::npos)
      << live.server->log();
}

// A configured folder or file that is briefly absent (an unmounted volume)
// empties nothing: it is listed under failed and its scenes keep serving.
TEST(LiveScenes, ReloadKeepsTheScenesOfAnAbsentPath) {
  ReloadSetup setup = start_reloadable("live_absent", make_temp_dir("live_absent_scenes") / "volume");
  const fs::path& mount = setup.scenes;
  httplib::Client& c = *setup.live.client;
  const auto reload = [&] { return admin_reload(c); };
  const auto first = versions(get(c, "/v1/scenes").body);
  ASSERT_EQ(first.size(), 2u);

  fs::rename(mount, mount.string() + ".away");
  Reply report = reload();
  ASSERT_EQ(report.status, 200) << report.raw;
  EXPECT_EQ(report.body["removed"], json::array()) << report.raw;
  EXPECT_EQ(report.body["kept"], json::array({"test_apartment", "test_studio"})) << report.raw;
  ASSERT_EQ(report.body["failed"].size(), 1u) << report.raw;
  EXPECT_NE(report.body["failed"][0]["problem"].get<std::string>().find("no such file or folder"), std::string::npos);
  EXPECT_EQ(versions(get(c, "/v1/scenes").body), first);
  EXPECT_EQ(post(c, "/v1/scenes/test_apartment/tools/count", json{{"class", "chair"}}).status, 200);

  fs::rename(mount.string() + ".away", mount);
  report = reload();
  EXPECT_EQ(report.body["unchanged"].size(), 2u) << report.raw;
  EXPECT_EQ(report.body["failed"].size(), 0u) << report.raw;
  // A file gone from a folder that is there is a removal, as before.
  fs::remove(mount / "studio.json");
  report = reload();
  EXPECT_EQ(report.body["removed"], json::array({"test_studio"})) << report.raw;
}

// One content's replies, computed once, keyed by its hash.
struct Expected {
  json distance, direction;
};

TEST(LiveScenes, AThousandReplacementsUnderEightHammeringClients) {
  Live live = start_live("live_hammer", scene_folder("live_hammer_scenes"));
  httplib::Client& c = *live.client;
  const std::string contents[2] = {apartment_scene().dump(), moved_sofa(apartment_scene(), 0.4).dump()};
  std::map<std::string, Expected> expected;
  for (const auto& content : contents) {
    const Reply written = put(c, "/v1/scenes/live", content);
    ASSERT_TRUE(written.status == 200 || written.status == 201) << written.raw;
    const Reply distance = post(c, "/v1/scenes/live/tools/distance", kDistance);
    const Reply direction = post(c, "/v1/scenes/live/bev/relative-direction", kDirection);
    ASSERT_EQ(distance.status, 200);
    ASSERT_EQ(direction.status, 200);
    expected[hash_of(written.body["scene_version"])] = {without_version(distance.body), without_version(direction.body)};
  }
  ASSERT_EQ(expected.size(), 2u);

  std::atomic<bool> writing{true};
  std::atomic<int> checked{0}, failures{0};
  std::vector<std::set<std::string>> seen(8);
  std::vector<std::string> problems(8);
  std::vector<std::thread> clients;
  for (int t = 0; t < 8; ++t) {
    clients.emplace_back([&, t] {
      httplib::Client hammer("127.0.0.1", live.server->port());
      hammer.set_read_timeout(30, 0);
      for (int i = 0; writing; ++i) {
        const bool bev = (i + t) % 2 == 1;
        const Reply r = bev ? post(hammer, "/v1/scenes/live/bev/relative-direction", kDirection)
                            : post(hammer, "/v1/scenes/live/tools/distance", kDistance);
        const std::string version = r.body.is_object() ? r.body.value("scene_version", "") : "";
        const auto it = expected.find(version.empty() ? "" : hash_of(version));
        if (r.status != 200 || it == expected.end() ||
            without_version(r.body) != (bev ? it->second.direction : it->second.distance)) {
          if (failures++ == 0) problems[t] = std::to_string(r.status) + " " + r.raw.substr(0, 300);
          continue;
        }
        seen[t].insert(version);
        ++checked;
      }
    });
  }
  for (int i = 0; i < 1000; ++i) {
    const Reply written = put(c, "/v1/scenes/live", contents[i % 2]);
    if (written.status != 200) {
      ADD_FAILURE() << "replacement " << i << ": " << written.raw;
      break;
    }
  }
  writing = false;
  for (auto& client : clients) client.join();
  std::set<std::string> versions_seen;
  for (const auto& s : seen) versions_seen.insert(s.begin(), s.end());
  EXPECT_EQ(failures.load(), 0) << [&] { std::string all; for (const auto& p : problems) all += p + "\n"; return all; }();
  EXPECT_GT(checked.load(), 1000);
  EXPECT_GT(versions_seen.size(), 10u) << "the clients saw too few versions to tell a swap from none";

  // Once the requests are over, only the served versions are alive: the two
  // file scenes' folder (test_apartment, test_studio, ...) and `live`.
  const size_t served = get(c, "/v1/scenes").body["scenes"].size();
  const auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  std::smatch live_versions;
  ASSERT_TRUE(std::regex_search(metrics->body, live_versions, std::regex("graft_scene_versions_live (\\d+)")));
  EXPECT_EQ(std::stoul(live_versions[1]), served);
  size_t folders = 0;
  for (const auto& entry : fs::directory_iterator(live.dir / "data" / "live")) folders += entry.is_directory();
  EXPECT_EQ(folders, 1u);
  std::ifstream status("/proc/" + std::to_string(live.server->pid()) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS", 0) == 0 || line.rfind("VmHWM", 0) == 0) std::printf("after 1000 replacements: %s\n", line.c_str());
  }
  std::printf("%d replies checked, %zu versions seen, %zu live versions\n", checked.load(), versions_seen.size(), served);
}

long rss_kb(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

size_t live_version_gauge(httplib::Client& c) {
  const auto metrics = c.Get("/metrics");
  std::smatch found;
  if (!metrics || !std::regex_search(metrics->body, found, std::regex("graft_scene_versions_live (\\d+)"))) return 0;
  return std::stoul(found[1]);
}

// A large scene's memory comes back when it is deleted: the live-version
// gauge returns to the served scenes, and the resident size after three
// PUT/DELETE cycles stays near the first's (generously: within 20 % plus
// 48 MiB) instead of growing by the scene's size each time.
TEST(LiveScenes, ALargeDeleteGivesItsMemoryBack) {
  Live live = start_live("live_memory", scene_folder("live_memory_scenes"));
  httplib::Client& c = *live.client;
  c.set_read_timeout(300, 0);
  const size_t served = get(c, "/v1/scenes").body["scenes"].size();
  const std::string big = grid_scene("big", 50000).dump();
  std::vector<long> after_delete;
  long with_scene = 0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    ASSERT_EQ(put(c, "/v1/scenes/big", big).status, 201);
    EXPECT_EQ(live_version_gauge(c), served + 1);
    with_scene = std::max(with_scene, rss_kb(live.server->pid()));
    ASSERT_EQ(del(c, "/v1/scenes/big").status, 200);
    EXPECT_EQ(live_version_gauge(c), served) << "cycle " << cycle;
    after_delete.push_back(rss_kb(live.server->pid()));
  }
  std::printf("RSS with the scene %ld KiB; after each DELETE %ld, %ld, %ld KiB\n", with_scene, after_delete[0],
              after_delete[1], after_delete[2]);
  EXPECT_LE(after_delete[2], after_delete[0] * 6 / 5 + 48 * 1024) << "memory kept growing with each cycle";
}

}  // namespace
}  // namespace graft::testing
