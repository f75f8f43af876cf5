#include "mock_replies.h"

#include <algorithm>
#include <ctime>
#include <sstream>

namespace mock_model {

using nlohmann::json;

namespace {

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

std::string content_problem(const json& content, const std::string& at) {
  if (content.is_string() || content.is_null()) return "";
  if (!content.is_array()) return at + " must be a string, an array of parts or null";
  for (size_t i = 0; i < content.size(); ++i) {
    const json& part = content[i];
    const std::string p = at + "[" + std::to_string(i) + "]";
    if (!part.is_object() || !part.contains("type") || !part["type"].is_string()) {
      return p + ".type is required";
    }
    const std::string type = part["type"];
    if (type == "text") {
      if (!part.contains("text") || !part["text"].is_string()) return p + ".text must be a string";
    } else if (type == "image_url") {
      if (!part.contains("image_url") || !part["image_url"].is_object() ||
          !part["image_url"].contains("url") || !part["image_url"]["url"].is_string()) {
        return p + ".image_url.url must be a string";
      }
      const std::string url = part["image_url"]["url"];
      if (!starts_with(url, "data:image/png;base64,") && !starts_with(url, "data:image/jpeg;base64,") &&
          !starts_with(url, "data:image/webp;base64,") && !starts_with(url, "http://") &&
          !starts_with(url, "https://")) {
        return p + ".image_url.url must be a data:image/png, image/jpeg or image/webp base64 URL or http(s)";
      }
    } else {
      return p + ".type '" + type + "' is not supported";
    }
  }
  return "";
}

std::string message_problem(const json& m, const std::string& at) {
  if (!m.is_object()) return at + " must be an object";
  if (!m.contains("role") || !m["role"].is_string()) return at + ".role is required";
  const std::string role = m["role"];
  if (role != "system" && role != "user" && role != "assistant" && role != "tool") {
    return at + ".role '" + role + "' is not one of system, user, assistant, tool";
  }
  const json content = m.value("content", json(nullptr));
  if (std::string p = content_problem(content, at + ".content"); !p.empty()) return p;
  if (role == "tool") {
    if (!m.contains("tool_call_id") || !m["tool_call_id"].is_string()) {
      return at + ".tool_call_id is required for role tool";
    }
  }
  if (role != "assistant" && content.is_null()) return at + ".content is required";
  if (m.contains("tool_calls")) {
    if (role != "assistant") return at + ".tool_calls is only allowed for role assistant";
    const json& calls = m["tool_calls"];
    if (!calls.is_array()) return at + ".tool_calls must be an array";
    for (size_t i = 0; i < calls.size(); ++i) {
      const std::string c = at + ".tool_calls[" + std::to_string(i) + "]";
      if (!calls[i].is_object() || !calls[i].contains("id") || !calls[i]["id"].is_string()) {
        return c + ".id is required";
      }
      const json fn = calls[i].value("function", json(nullptr));
      if (!fn.is_object() || !fn.contains("name") || !fn["name"].is_string()) {
        return c + ".function.name is required";
      }
      // OpenAI insists on a JSON string here; so does the mock.
      if (!fn.contains("arguments") || !fn["arguments"].is_string()) {
        return c + ".function.arguments must be a JSON string";
      }
    }
  }
  return "";
}

// OpenAI's ordering rule: an assistant message with tool_calls must be
// followed directly by one tool message per call id, and a tool message must
// answer such a call.
std::string tool_turn_problem(const json& messages) {
  std::vector<std::string> unanswered;
  size_t asked_at = 0;
  auto unanswered_problem = [&] {
    std::string ids;
    for (const auto& id : unanswered) ids += (ids.empty() ? "" : ", ") + id;
    return "messages[" + std::to_string(asked_at) +
           "] has tool_calls without following tool messages for: " + ids;
  };
  for (size_t i = 0; i < messages.size(); ++i) {
    const json& m = messages[i];
    if (m["role"] == "tool") {
      const auto it = std::find(unanswered.begin(), unanswered.end(), m["tool_call_id"].get<std::string>());
      if (it == unanswered.end()) {
        return "messages[" + std::to_string(i) +
               "] with role 'tool' must answer a tool_call id of the assistant message before it";
      }
      unanswered.erase(it);
      continue;
    }
    if (!unanswered.empty()) return unanswered_problem();
    if (m.contains("tool_calls")) {
      for (const json& call : m["tool_calls"]) unanswered.push_back(call["id"]);
      asked_at = i;
    }
  }
  return unanswered.empty() ? "" : unanswered_problem();
}

std::string error_type_for(int status) {
  if (status == 401) return "authentication_error";
  if (status == 429) return "rate_limit_error";
  if (status >= 500) return "server_error";
  return "invalid_request_error";
}

long word_count(const std::string& text) {
  std::istringstream in(text);
  long n = 0;
  for (std::string w; in >> w;) ++n;
  return n;
}

// What both APIs require: an object with a model, messages and no streaming
// (`streams_by_default`: Ollama streams unless told not to).
std::string envelope_problem(const json& body, bool streams_by_default) {
  if (!body.is_object()) return "body must be a JSON object";
  if (!body.contains("model") || !body["model"].is_string() || body["model"].get<std::string>().empty()) {
    return "model is required";
  }
  if (body.value("stream", streams_by_default)) return "stream must be false (the mock does not stream)";
  if (!body.contains("messages") || !body["messages"].is_array() || body["messages"].empty()) {
    return "messages must be a non-empty array";
  }
  return "";
}

}  // namespace

std::string chat_request_problem(const json& body) {
  if (std::string p = envelope_problem(body, false); !p.empty()) return p;
  const json& messages = body["messages"];
  for (size_t i = 0; i < messages.size(); ++i) {
    if (std::string p = message_problem(messages[i], "messages[" + std::to_string(i) + "]"); !p.empty()) {
      return p;
    }
  }
  if (std::string p = tool_turn_problem(messages); !p.empty()) return p;
  json tool_names = json::array();
  if (body.contains("tools")) {
    const json& tools = body["tools"];
    if (!tools.is_array()) return "tools must be an array";
    for (size_t i = 0; i < tools.size(); ++i) {
      const std::string t = "tools[" + std::to_string(i) + "]";
      if (!tools[i].is_object() || tools[i].value("type", "") != "function") {
        return t + ".type must be 'function'";
      }
      const json fn = tools[i].value("function", json(nullptr));
      if (!fn.is_object() || !fn.contains("name") || !fn["name"].is_string()) {
        return t + ".function.name is required";
      }
      tool_names.push_back(fn["name"]);
    }
  }
  if (body.contains("tool_choice")) {
    const json& choice = body["tool_choice"];
    if (choice.is_string()) {
      const std::string c = choice;
      if (c != "auto" && c != "none" && c != "required") {
        return "tool_choice '" + c + "' is not one of auto, none, required";
      }
    } else if (choice.is_object()) {
      const json fn = choice.value("function", json(nullptr));
      if (!fn.is_object() || !fn.contains("name") || !fn["name"].is_string()) {
        return "tool_choice.function.name is required";
      }
      if (std::find(tool_names.begin(), tool_names.end(), fn["name"]) == tool_names.end()) {
        return "tool_choice names function '" + fn["name"].get<std::string>() + "' not in tools";
      }
    } else {
      return "tool_choice must be a string or an object";
    }
  }
  return "";
}

std::string ollama_request_problem(const json& body) {
  if (std::string p = envelope_problem(body, true); !p.empty()) return p;
  for (size_t i = 0; i < body["messages"].size(); ++i) {
    const json& m = body["messages"][i];
    const std::string at = "messages[" + std::to_string(i) + "]";
    if (!m.is_object() || !m.contains("role") || !m["role"].is_string()) return at + ".role is required";
    if (!m.contains("content") || !m["content"].is_string()) return at + ".content must be a string";
    for (const json& image : m.value("images", json::array())) {
      if (!image.is_string() || starts_with(image.get<std::string>(), "data:")) {
        return at + ".images must be base64 strings without a data: prefix";
      }
    }
    for (const json& call : m.value("tool_calls", json::array())) {
      if (!call.contains("function") || !call["function"].value("arguments", json()).is_object()) {
        return at + ".tool_calls[].function.arguments must be an object";
      }
    }
  }
  if (body.contains("options") && !body["options"].is_object()) return "options must be an object";
  for (const char* openai_only : {"max_tokens", "max_completion_tokens", "tool_choice", "temperature"}) {
    if (body.contains(openai_only)) return std::string(openai_only) + " is not a field of /api/chat (options holds them)";
  }
  return "";
}

json ollama_chat_body(const json& item, const json& request) {
  json message = {{"role", "assistant"}, {"content", item.value("text", "")}};
  if (item.contains("tool_call")) {
    const json& call = item["tool_call"];
    message["tool_calls"] = json::array(
        {{{"function", {{"name", call["name"]}, {"arguments", call.value("arguments", json::object())}}}}});
  }
  return {{"model", request["model"]},
          {"created_at", "2025-01-01T00:00:00Z"},
          {"message", message},
          {"done", true},
          {"done_reason", item.value("finish_reason", "stop")},
          {"prompt_eval_count", 10},
          {"eval_count", word_count(item.value("text", ""))}};
}

std::string script_item_problem(const json& item, const std::string& where) {
  if (!item.is_object()) return where + " must be an object";
  // A reply recorded from a real server, answered verbatim with status 200.
  if (item.contains("raw")) return item["raw"].is_object() ? "" : where + ".raw must be a JSON object";
  if (item.contains("text") && !item["text"].is_string()) return where + ".text must be a string";
  if (item.contains("tool_call")) {
    const json& call = item["tool_call"];
    if (!call.is_object() || !call.contains("name") || !call["name"].is_string()) {
      return where + ".tool_call.name must be a string";
    }
    if (call.contains("arguments") && !call["arguments"].is_object() && !call["arguments"].is_string()) {
      return where + ".tool_call.arguments must be an object or a string";
    }
    const std::string as = call.value("arguments_as", "string");
    if (as != "string" && as != "object") {
      return where + ".tool_call.arguments_as must be 'string' or 'object'";
    }
  }
  if (!item.contains("fault")) {
    if (!item.contains("text") && !item.contains("tool_call")) {
      return where + " needs text, tool_call or fault";
    }
    return "";
  }
  if (!item["fault"].is_string()) return where + ".fault must be a string";
  const std::string fault = item["fault"];
  if (fault == "delay") {
    if (!item.contains("ms") || !item["ms"].is_number_integer() || item["ms"].get<long>() < 0) {
      return where + ".ms must be a non-negative integer";
    }
  } else if (fault == "status") {
    if (!item.contains("status") || !item["status"].is_number_integer() ||
        item["status"].get<int>() < 400 || item["status"].get<int>() > 599) {
      return where + ".status must be an integer in 400..599";
    }
    const std::string shape = item.value("error_shape", "openai");
    if (shape != "openai" && shape != "vllm") return where + ".error_shape must be 'openai' or 'vllm'";
    if (item.contains("retry_after") && !item["retry_after"].is_number_integer() &&
        !item["retry_after"].is_string()) {
      return where + ".retry_after must be an integer (seconds) or a string (sent as written)";
    }
    if (item.contains("retry_after_ms") && !item["retry_after_ms"].is_string()) {
      return where + ".retry_after_ms must be a string (sent as written)";
    }
  } else if (fault == "malformed") {
    if (item.contains("body") && !item["body"].is_string()) return where + ".body must be a string";
  } else if (fault == "headers") {
    if (!item.contains("bytes") || !item["bytes"].is_number_integer() || item["bytes"].get<long>() < 1 ||
        item["bytes"].get<long>() > (64L << 20)) {
      return where + ".bytes must be an integer in 1..67108864";
    }
  } else if (fault != "drop" && fault != "hold") {
    return where + ".fault '" + fault + "' is not one of delay, hold, status, malformed, drop, headers";
  }
  return "";
}

json completion_body(const json& item, const json& request, long seq) {
  json message = {{"role", "assistant"}, {"content", nullptr}};
  if (item.contains("text")) message["content"] = item["text"];
  std::string finish = "stop";
  long completion_tokens = word_count(item.value("text", ""));
  if (item.contains("tool_call")) {
    const json& call = item["tool_call"];
    json arguments = call.value("arguments", json::object());
    // A string in the script goes out verbatim (lets tests send broken JSON).
    if (arguments.is_object() && call.value("arguments_as", "string") == "string") {
      arguments = arguments.dump();
    }
    message["tool_calls"] = json::array(
        {{{"id", call.value("id", "call_mock_" + std::to_string(seq))},
          {"type", "function"},
          {"function", {{"name", call["name"]}, {"arguments", arguments}}}}});
    finish = "tool_calls";
    completion_tokens += 10;
  }
  long prompt_tokens = 0;
  for (const json& m : request["messages"]) {
    const json content = m.value("content", json(nullptr));
    if (content.is_string()) prompt_tokens += word_count(content);
    if (content.is_array()) {
      for (const json& part : content) prompt_tokens += word_count(part.value("text", ""));
    }
  }
  json body = {{"id", "chatcmpl-mock-" + std::to_string(seq)},
               {"object", "chat.completion"},
               {"created", static_cast<long>(std::time(nullptr))},
               {"model", request["model"]},
               {"choices",
                json::array({{{"index", 0},
                              {"message", message},
                              {"finish_reason", item.value("finish_reason", finish)}}})}};
  body["usage"] = item.contains("usage") ? item["usage"]
                                         : json{{"prompt_tokens", prompt_tokens},
                                                {"completion_tokens", completion_tokens},
                                                {"total_tokens", prompt_tokens + completion_tokens}};
  if (body["usage"].is_null()) body.erase("usage");
  return body;
}

json error_body(int status, const std::string& message, const std::string& shape) {
  if (shape == "vllm") {
    return {{"object", "error"},
            {"message", message},
            {"type", status >= 500 ? "InternalServerError" : "BadRequestError"},
            {"param", nullptr},
            {"code", status}};
  }
  return {{"error",
           {{"message", message}, {"type", error_type_for(status)}, {"param", nullptr}, {"code", status}}}};
}

int image_count(const json& request) {
  int n = 0;
  if (!request.is_object()) return n;
  for (const json& m : request.value("messages", json::array())) {
    const json content = m.is_object() ? m.value("content", json(nullptr)) : json(nullptr);
    if (!content.is_array()) continue;
    for (const json& part : content) {
      if (part.is_object() && part.value("type", "") == "image_url") ++n;
    }
  }
  return n;
}

}  // namespace mock_model
