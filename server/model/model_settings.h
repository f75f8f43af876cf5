// The config's "model" section, read and checked by the model client's own
// module in the units the file states: the client's settings (ClientConfig)
// and what the server around it needs (the gate's places, the readiness
// check, the completion tokens asked for).
#pragma once

#include "model/chat_client.h"
#include "settings_section.h"

namespace graft::model {

struct ModelSettings {
  // base_url, model, api_key_env, timeout_s, attempt_timeout_s, retries,
  // max_images, dialect, context_tokens, tool_calls, connect_timeout_s,
  // backoff_base_s, backoff_max_s, max_reply_bytes. Its reply_limits come
  // from another section (limits.model_json): the server sets them.
  ClientConfig client;
  int max_tokens = 0;           // completion tokens asked for per call
  bool check_ready = false;     // /ready also asks the model server for its models
  double check_interval_s = 0;  // how often that is asked (each ask within it)
  int max_concurrent = 0;       // model calls in flight at once
  int max_queue = 0;            // calls waiting for a place; beyond them 429
};

// Reads every key of `model`; the caller refuses the others (finish()).
ModelSettings read_model_settings(server::SettingsSection& model);

}  // namespace graft::model
