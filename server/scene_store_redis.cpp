#include "scene_store_redis.h"

#include <hiredis/hiredis.h>
#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/error.h"

namespace graft::server {

namespace {

const std::string kPrefix = "graft:";

// KEYS: index, scene, counter. ARGV: id, op, expected, counter floor, hash,
// body, tar, channel. Returns {1, new state} or {0, current state}. The
// counter is read and set in the script, so it is the store's: global and
// never reused.
const char* const kCommitScript = R"lua(
local current = redis.call('HGET', KEYS[1], ARGV[1])
if not current or current == 'deleted' then current = '' end
if current ~= ARGV[3] then return {0, current} end
-- Above every counter a replica gave the id (its file's versions) too.
local counter = math.max(tonumber(redis.call('GET', KEYS[3]) or '0'), tonumber(ARGV[4]))
local state = 'deleted'
if ARGV[2] == 'remove' then
  redis.call('DEL', KEYS[2])
else
  counter = counter + 1
  state = string.format('%d', counter) .. '-' .. ARGV[5]
  local n = 0
  if ARGV[2] == 'put' then
    redis.call('DEL', KEYS[2])
  else
    n = tonumber(redis.call('HGET', KEYS[2], 'n') or '0')
  end
  redis.call('HSET', KEYS[2], 'n', n + 1, 'v' .. n, state, 'b' .. n, ARGV[6], 't' .. n, ARGV[7])
end
redis.call('SET', KEYS[3], string.format('%d', counter))
redis.call('HSET', KEYS[1], ARGV[1], state)
local now = redis.call('TIME')
redis.call('PUBLISH', ARGV[8], ARGV[1] .. '\n' .. state .. '\n' .. now[1] .. '.' .. string.format('%06d', now[2]))
return {1, state}
)lua";

// KEYS: index, scene. ARGV: id. The id's state and its parts, read at once.
const char* const kFetchScript = R"lua(
return {redis.call('HGET', KEYS[1], ARGV[1]) or '', redis.call('HGETALL', KEYS[2])}
)lua";

struct ReplyFree {
  void operator()(redisReply* reply) const { freeReplyObject(reply); }
};
using Reply = std::unique_ptr<redisReply, ReplyFree>;

Error unavailable(const std::string& why, int retry_after_s) {
  return Error(ErrorKind::StoreUnavailable, "the scene store (Redis) is unavailable: " + why,
               Details{{"retry_after_s", retry_after_s}});
}

timeval to_timeval(double seconds) {
  timeval tv{};
  tv.tv_sec = static_cast<long>(seconds);
  tv.tv_usec = static_cast<long>((seconds - static_cast<double>(tv.tv_sec)) * 1e6);
  return tv;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string text(const redisReply* reply) {
  if (!reply || (reply->type != REDIS_REPLY_STRING && reply->type != REDIS_REPLY_STATUS)) return "";
  return std::string(reply->str, reply->len);
}

// A command on `context`; throws std::runtime_error for a broken connection
// (context->err is then set) or an error reply.
Reply run_command(redisContext& context, const std::vector<std::string_view>& args) {
  std::vector<const char*> argv;
  std::vector<size_t> lengths;
  for (const auto& arg : args) {
    argv.push_back(arg.data());
    lengths.push_back(arg.size());
  }
  Reply reply(static_cast<redisReply*>(
      redisCommandArgv(&context, static_cast<int>(argv.size()), argv.data(), lengths.data())));
  if (!reply) throw std::runtime_error(context.errstr[0] ? context.errstr : "no reply");
  if (reply->type == REDIS_REPLY_ERROR) throw std::runtime_error(std::string(reply->str, reply->len));
  return reply;
}

}  // namespace

SceneStoreSettings read_scene_store_settings(SettingsSection& s, std::uintmax_t max_scene_bytes) {
  SceneStoreSettings out;
  const std::string store = s.text("store");
  if (store != "local" && store != "redis") s.fail("store", "must be \"local\" or \"redis\", got '" + store + "'");
  out.shared = store == "redis";
  const std::string url = s.text_or_empty("redis_url");
  if (out.shared) {
    try {
      out.redis = RedisStoreSettings::from_url(url);
    } catch (const Error& e) {
      s.fail("redis_url", e.message());
    }
    // Redis holds a value (a scene's body) of at most proto-max-bulk-len, 512 MiB by default.
    if (max_scene_bytes > (std::uintmax_t{512} << 20)) {
      s.fail("max_scene_bytes", "must be at most 536870912 (512 MiB, Redis's largest value) with live.store \"redis\"");
    }
  }
  out.redis_password_env = s.text_or_empty("redis_password_env");
  out.require_store = s.flag("require_store");
  out.ready_while_store_down = s.flag("ready_while_store_down");
  out.redis.resync_s = s.number("resync_s", 0.1, 3600);
  out.redis.timeout_s = s.number("store_timeout_s", 0.05, 60);
  out.redis.reconnect_max_s = s.number("reconnect_max_s", 0.05, 60);
  return out;
}

RedisStoreSettings RedisStoreSettings::from_url(const std::string& url) {
  const auto refuse = [&url](const std::string& why) {
    return Error(ErrorKind::BadArgument, "live.redis_url '" + url + "': " + why);
  };
  const std::string scheme = "redis://";
  if (url.rfind("rediss://", 0) == 0) {
    throw refuse("TLS (rediss://) needs hiredis 1.0 with its SSL library; Debian 12's hiredis 0.14 has none: "
                 "reach Redis over a private network or a TLS tunnel");
  }
  if (url.rfind(scheme, 0) != 0) throw refuse("must start with redis://");
  RedisStoreSettings settings;
  std::string rest = url.substr(scheme.size());
  const auto at = rest.find('@');
  if (at != std::string::npos) {
    settings.username = rest.substr(0, at);
    if (settings.username.find(':') != std::string::npos) {
      throw refuse("no password in the URL: name its environment variable in live.redis_password_env");
    }
    rest = rest.substr(at + 1);
  }
  const auto slash = rest.find('/');
  if (slash != std::string::npos) {
    const std::string db = rest.substr(slash + 1);
    if (!db.empty()) {
      if (db.find_first_not_of("0123456789") != std::string::npos || db.size() > 4) throw refuse("the db must be a number");
      settings.db = std::stoi(db);
    }
    rest = rest.substr(0, slash);
  }
  const auto colon = rest.rfind(':');
  if (colon != std::string::npos) {
    const std::string port = rest.substr(colon + 1);
    if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(port) < 1 || std::stoi(port) > 65535) {
      throw refuse("the port must be 1-65535");
    }
    settings.port = std::stoi(port);
    rest = rest.substr(0, colon);
  }
  if (rest.empty()) throw refuse("no host");
  settings.host = rest;
  return settings;
}

void RedisSceneStore::ContextFree::operator()(redisContext* context) const { redisFree(context); }

RedisSceneStore::RedisSceneStore(RedisStoreSettings settings)
    : settings_(std::move(settings)), channel_(kPrefix + "changes:" + std::to_string(settings_.db)) {}

RedisSceneStore::~RedisSceneStore() {
  stop_ = true;
  if (follower_.joinable()) follower_.join();
}

RedisSceneStore::Context RedisSceneStore::connect() const {
  Context context(redisConnectWithTimeout(settings_.host.c_str(), settings_.port, to_timeval(settings_.timeout_s)));
  if (!context) throw std::runtime_error("out of memory");
  if (context->err) throw std::runtime_error(context->errstr);
  redisSetTimeout(context.get(), to_timeval(settings_.timeout_s));
  if (!settings_.password.empty()) {
    if (settings_.username.empty()) {
      run_command(*context, {"AUTH", settings_.password});
    } else {
      run_command(*context, {"AUTH", settings_.username, settings_.password});
    }
  }
  if (settings_.db != 0) run_command(*context, {"SELECT", std::to_string(settings_.db)});
  return context;
}

int RedisSceneStore::retry_after_s() const {
  return std::max(1, static_cast<int>(std::ceil(settings_.reconnect_max_s)));
}

template <typename Use>
auto RedisSceneStore::with_commands(Use use) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  try {
    if (!commands_) commands_ = connect();
    return use(*commands_);
  } catch (const std::runtime_error& e) {
    if (commands_ && commands_->err) commands_.reset();  // broken: connect again next time
    throw unavailable(e.what(), retry_after_s());
  }
}

RedisSceneStore::Commit RedisSceneStore::commit(Op op, const std::string& scene_id, const std::string& expected,
                                                std::uint64_t counter_floor, const std::string& hash,
                                                std::string_view body, bool tar) {
  // A replica that does not hear the others' notices must not write either.
  if (!up_) throw unavailable(status().error, retry_after_s());
  const char* op_name = op == Op::Put ? "put" : op == Op::Append ? "append" : "remove";
  const std::string index = kPrefix + "index", scene = kPrefix + "scene:" + scene_id,
                    counter = kPrefix + "counter:" + scene_id, floor = std::to_string(counter_floor);
  return with_commands([&](redisContext& context) {
    const Reply reply = run_command(context, {"EVAL", kCommitScript, "3", index, scene, counter, scene_id, op_name,
                                              expected, floor, hash, body, tar ? "1" : "0", channel_});
    if (reply->type != REDIS_REPLY_ARRAY || reply->elements != 2) throw std::runtime_error("unexpected commit reply");
    return Commit{reply->element[0]->integer == 1, text(reply->element[1])};
  });
}

std::string RedisSceneStore::state_of(const std::string& scene_id) {
  return with_commands([&](redisContext& context) {
    return text(run_command(context, {"HGET", kPrefix + "index", scene_id}).get());
  });
}

RedisSceneStore::Record RedisSceneStore::fetch(const std::string& scene_id) {
  return with_commands([&](redisContext& context) {
    const Reply reply =
        run_command(context, {"EVAL", kFetchScript, "2", kPrefix + "index", kPrefix + "scene:" + scene_id, scene_id});
    if (reply->type != REDIS_REPLY_ARRAY || reply->elements != 2 || reply->element[1]->type != REDIS_REPLY_ARRAY)
      throw std::runtime_error("unexpected fetch reply");
    Record record{text(reply->element[0]), {}};
    std::map<std::string, std::string> fields;
    const redisReply* pairs = reply->element[1];
    for (size_t i = 0; i + 1 < pairs->elements; i += 2) fields[text(pairs->element[i])] = text(pairs->element[i + 1]);
    const std::size_t n = fields.count("n") ? std::stoul(fields["n"]) : 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string tag = std::to_string(i);
      record.parts.push_back(Part{fields["v" + tag], std::move(fields["b" + tag]), fields["t" + tag] == "1"});
    }
    return record;
  });
}

std::map<std::string, std::string> RedisSceneStore::states() {
  return with_commands([&](redisContext& context) {
    const Reply reply = run_command(context, {"HGETALL", kPrefix + "index"});
    std::map<std::string, std::string> out;
    for (size_t i = 0; i + 1 < reply->elements; i += 2) out[text(reply->element[i])] = text(reply->element[i + 1]);
    return out;
  });
}

void RedisSceneStore::follow(Listener listener) {
  if (follower_.joinable()) return;
  follower_ = std::thread([this, listener = std::move(listener)] { run(listener); });
}

RedisSceneStore::Status RedisSceneStore::status() const {
  Status status;
  status.up = up_;
  status.reconnects = reconnects_;
  status.lag_s = static_cast<double>(lag_us_) / 1e6;
  std::lock_guard<std::mutex> lock(error_mutex_);
  status.error = error_;
  return status;
}

void RedisSceneStore::run(Listener listener) {
  double backoff_s = 0.05;
  bool connected_before = false;
  while (!stop_) {
    try {
      Context subscriber = connect();
      run_command(*subscriber, {"SUBSCRIBE", channel_});
      {
        // The old command connection may be half dead: start afresh.
        std::lock_guard<std::mutex> lock(command_mutex_);
        commands_.reset();
      }
      listener.resync();  // what the notices missed while away
      if (connected_before) ++reconnects_;
      connected_before = true;
      up_ = true;
      std::fprintf(stderr, "graft-server: following the scene store at %s:%d\n", settings_.host.c_str(),
                   settings_.port);
      backoff_s = 0.05;
      double next_resync_s = now_s() + settings_.resync_s;
      while (!stop_) receive(*subscriber, listener, next_resync_s);
    } catch (const std::exception& e) {
      const bool was_up = up_.exchange(false);
      {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (was_up || error_ != e.what()) {
          std::fprintf(stderr, "graft-server: the scene store is unavailable (%s); reconnecting\n", e.what());
        }
        error_ = e.what();
      }
      const double until = now_s() + backoff_s;
      while (!stop_ && now_s() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      backoff_s = std::min(backoff_s * 2, settings_.reconnect_max_s);
    }
  }
  up_ = false;
}

void RedisSceneStore::receive(redisContext& subscriber, const Listener& listener, double& next_resync_s) {
  void* raw = nullptr;
  while (redisGetReplyFromReader(&subscriber, &raw) == REDIS_OK && raw) {
    const Reply reply(static_cast<redisReply*>(raw));
    raw = nullptr;
    if (reply->type != REDIS_REPLY_ARRAY || reply->elements != 3 || text(reply->element[0]) != "message") continue;
    const std::string message = text(reply->element[2]);
    const auto first = message.find('\n'), second = message.find('\n', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const double committed = std::atof(message.c_str() + second + 1);
    const double wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    lag_us_ = static_cast<std::int64_t>(std::max(0.0, wall - committed) * 1e6);
    listener.changed(message.substr(0, first), message.substr(first + 1, second - first - 1));
  }
  if (subscriber.err) throw std::runtime_error(subscriber.errstr);
  const double now = now_s();
  if (now >= next_resync_s) {
    listener.resync();
    next_resync_s = now + settings_.resync_s;
    return;
  }
  // Wake for the stop flag and the next resync.
  pollfd ready{subscriber.fd, POLLIN, 0};
  const int wait_ms = static_cast<int>(std::min(200.0, (next_resync_s - now) * 1000)) + 1;
  if (::poll(&ready, 1, wait_ms) > 0 && redisBufferRead(&subscriber) != REDIS_OK) {
    throw std::runtime_error(subscriber.errstr[0] ? subscriber.errstr : "the connection closed");
  }
}

}  // namespace graft::server
