#include "model/model_settings.h"

#include "model/dialect.h"

namespace graft::model {

ModelSettings read_model_settings(server::SettingsSection& s) {
  ModelSettings m;
  ClientConfig& c = m.client;
  c.base_url = s.text("base_url");
  if (c.base_url.rfind("http://", 0) != 0 && c.base_url.rfind("https://", 0) != 0)
    s.fail("base_url", "must start with http:// or https://");
  c.model = s.text("model");
  c.api_key_env = s.text("api_key_env");
  c.timeout_s = s.number("timeout_s", 0.001, 3600);
  c.attempt_timeout_s = s.number("attempt_timeout_s", 0.001, 3600);
  c.retries = static_cast<int>(s.integer("retries", 0, 10));
  c.max_images = static_cast<int>(s.integer("max_images", 0, 64));
  c.dialect = s.text("dialect");
  if (!find_dialect(c.dialect)) s.fail("dialect", "must be one of " + dialect_list() + ", got '" + c.dialect + "'");
  m.max_tokens = static_cast<int>(s.integer("max_tokens", 1, 1000000));
  c.context_tokens = static_cast<int>(s.integer("context_tokens", 0, 10000000));
  c.tool_calls = s.flag("tool_calls");
  m.check_ready = s.flag("check_ready");
  m.check_interval_s = s.number("check_interval_s", 0.1, 3600);
  m.max_concurrent = static_cast<int>(s.integer("max_concurrent", 1, 4096));
  m.max_queue = static_cast<int>(s.integer("max_queue", 0, 4096));
  c.connect_timeout_s = s.number("connect_timeout_s", 0.001, 3600);
  c.backoff_base_s = s.number("backoff_base_s", 0, 3600);
  c.backoff_max_s = s.number("backoff_max_s", 0, 3600);
  c.max_reply_bytes = static_cast<std::size_t>(s.integer("max_reply_bytes", 1024, 1LL << 30));
  return m;
}

}  // namespace graft::model
