#include "dialect_wire.h"

#include <algorithm>
#include <cctype>

#include "common/error.h"

namespace graft::model::detail {

using nlohmann::json;

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

constexpr const char* kReplyFormat =
    "To answer, call exactly one of the functions below. Reply with only one JSON object, "
    "{\"name\": <function name>, \"arguments\": {<argument>: <value>, ...}}, and nothing else.\n"
    "Functions:\n";

// One line per function: its name, what it does, and its parameters' schema.
std::string function_list(const json& tools) {
  std::string list;
  for (const json& tool : tools) {
    const json function = tool.is_object() ? tool.value("function", json::object()) : json::object();
    if (!function.is_object()) continue;
    list += "- " + function.value("name", std::string()) + ": " + function.value("description", std::string()) +
            " Arguments: " + function.value("parameters", json::object()).dump() + "\n";
  }
  return list;
}

// The message's content as parts, so two user turns can become one.
json as_parts(const json& content) {
  if (content.is_array()) return content;
  return json::array({{{"type", "text"}, {"text", content.is_string() ? content.get<std::string>() : ""}}});
}

// Where the object opened at `open` closes, skipping braces inside strings;
// npos when it never does.
size_t matching_brace(const std::string& text, size_t open) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = open; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{') {
      ++depth;
    } else if (c == '}' && --depth == 0) {
      return i;
    }
  }
  return std::string::npos;
}

}  // namespace

bool refuses_tools(long status, const std::string& upstream_message) {
  // Key, quota, routing and overload answers are about something else.
  if (status == 401 || status == 403 || status == 404 || status == 408 || status == 429 || status == 503) {
    return false;
  }
  return status >= 400 && lower(upstream_message).find("tool") != std::string::npos;
}

json prompt_routing_messages(const json& messages, const json& tools) {
  json out = json::array();
  std::string system;
  for (const json& message : messages) {
    const std::string role = message.value("role", std::string());
    if (role == "system") {
      system += (system.empty() ? "" : "\n") + message.value("content", std::string());
    } else if (role == "assistant" && message.contains("tool_calls")) {
      // The call as the model would have written it under this prompt.
      std::string text = message.value("content", json(nullptr)).is_string() ? message["content"].get<std::string>()
                                                                               : std::string();
      for (const json& call : message["tool_calls"]) {
        json arguments = json::parse(call["function"].value("arguments", std::string("{}")), nullptr, false);
        if (arguments.is_discarded()) arguments = json::object();
        text += (text.empty() ? "" : "\n") +
                json{{"name", call["function"]["name"]}, {"arguments", arguments}}.dump();
      }
      out.push_back({{"role", "assistant"}, {"content", text}});
    } else if (role == "tool") {
      const json result = {{"type", "text"}, {"text", "Result of the call: " + message.value("content", std::string())}};
      out.push_back({{"role", "user"}, {"content", json::array({result})}});
    } else if (role == "user" && !out.empty() && out.back()["role"] == "user") {
      json parts = as_parts(out.back()["content"]);
      for (const json& part : as_parts(message["content"])) parts.push_back(part);
      out.back()["content"] = std::move(parts);
    } else {
      out.push_back(message);
    }
  }
  if (!tools.is_null()) system += (system.empty() ? "" : "\n\n") + std::string(kReplyFormat) + function_list(tools);
  if (!system.empty()) out.insert(out.begin(), json{{"role", "system"}, {"content", system}});
  return out;
}

std::optional<ToolCall> tool_call_in_text(const std::string& text, const json& tools,
                                          const json_input::Limits& limits) {
  std::vector<std::string> names;
  for (const json& tool : tools) {
    if (tool.is_object() && tool.contains("function") && tool["function"].is_object() &&
        tool["function"].contains("name") && tool["function"]["name"].is_string()) {
      names.push_back(tool["function"]["name"]);
    }
  }
  // Models wrap the object in prose or a ```json fence: read the object each
  // of the first few '{' opens, up to its matching '}'.
  constexpr int kCandidates = 16;
  int tried = 0;
  for (size_t open = text.find('{'); open != std::string::npos && tried < kCandidates;
       open = text.find('{', open + 1), ++tried) {
    const size_t close = matching_brace(text, open);
    if (close == std::string::npos) break;
    json parsed;
    try {
      parsed = json_input::parse(text.substr(open, close - open + 1), limits);
    } catch (const json_input::InputError&) {
      continue;
    }
    if (!parsed.is_object() || !parsed.contains("name") || !parsed["name"].is_string()) continue;
    const std::string name = parsed["name"];
    const json arguments = parsed.value("arguments", json::object());
    if (std::find(names.begin(), names.end(), name) == names.end() || !arguments.is_object()) continue;
    return ToolCall{"call_0", name, arguments};
  }
  return std::nullopt;
}

std::string ollama_chat_endpoint(const std::string& base_url) {
  std::string root = base_url;
  while (!root.empty() && root.back() == '/') root.pop_back();
  if (root.size() >= 3 && root.compare(root.size() - 3, 3, "/v1") == 0) root.resize(root.size() - 3);
  return root + "/api/chat";
}

json ollama_chat_request(const json& openai_body, const std::string& token_limit_field, int context_tokens) {
  json messages = json::array();
  json tool_names = json::object();  // call id -> function name, for the tool turns
  for (const json& message : openai_body["messages"]) {
    json native = {{"role", message["role"]}, {"content", ""}};
    const json content = message.value("content", json(nullptr));
    if (content.is_string()) native["content"] = content;
    if (content.is_array()) {
      std::string text;
      json images = json::array();
      for (const json& part : content) {
        if (part.value("type", "") == "text") text += (text.empty() ? "" : "\n") + part.value("text", std::string());
        if (part.value("type", "") == "image_url") {
          const std::string url = part["image_url"].value("url", std::string());
          const size_t comma = url.find(";base64,");
          if (comma != std::string::npos) images.push_back(url.substr(comma + 8));
        }
      }
      native["content"] = text;
      if (!images.empty()) native["images"] = std::move(images);
    }
    if (message.contains("tool_calls")) {
      json calls = json::array();
      for (const json& call : message["tool_calls"]) {
        json arguments = json::parse(call["function"].value("arguments", std::string("{}")), nullptr, false);
        if (!arguments.is_object()) arguments = json::object();
        tool_names[call.value("id", std::string())] = call["function"]["name"];
        calls.push_back({{"function", {{"name", call["function"]["name"]}, {"arguments", arguments}}}});
      }
      native["tool_calls"] = std::move(calls);
    }
    if (message.contains("tool_call_id")) {
      const std::string id = message["tool_call_id"];
      if (tool_names.contains(id)) native["tool_name"] = tool_names[id];
    }
    messages.push_back(std::move(native));
  }
  json options = json::object();
  if (context_tokens > 0) options["num_ctx"] = context_tokens;
  if (openai_body.contains(token_limit_field)) options["num_predict"] = openai_body[token_limit_field];
  if (openai_body.contains("temperature")) options["temperature"] = openai_body["temperature"];
  json body = {{"model", openai_body["model"]}, {"messages", std::move(messages)}, {"stream", false},
               {"options", std::move(options)}};
  if (openai_body.contains("tools")) body["tools"] = openai_body["tools"];
  return body;
}

json completion_from_ollama(const json& reply, const std::string& endpoint) {
  if (!reply.is_object() || !reply.contains("message") || !reply["message"].is_object()) {
    throw Error(ErrorKind::Upstream, "malformed reply from " + endpoint + ": message is missing",
                {{"endpoint", endpoint}});
  }
  json message = reply["message"];
  const bool called = message.contains("tool_calls") && message["tool_calls"].is_array() &&
                      !message["tool_calls"].empty();
  std::string finish = reply.value("done_reason", json(nullptr)).is_string() ? reply["done_reason"].get<std::string>()
                                                                              : "";
  if (called) finish = "tool_calls";
  json completion = {{"object", "chat.completion"},
                     {"model", reply.value("model", json(nullptr))},
                     {"choices", json::array({{{"index", 0}, {"message", message}, {"finish_reason", finish}}})}};
  const json prompt = reply.value("prompt_eval_count", json(nullptr));
  const json generated = reply.value("eval_count", json(nullptr));
  if (prompt.is_number_integer() && generated.is_number_integer()) {
    completion["usage"] = {{"prompt_tokens", prompt}, {"completion_tokens", generated}};
  }
  return completion;
}

}  // namespace graft::model::detail
