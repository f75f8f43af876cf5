#include "wire_format.h"

#include "common/base64.h"
#include "common/error.h"

namespace graft::model {

using nlohmann::json;

ContentPart ContentPart::text(std::string text) {
  ContentPart part;
  part.text_or_bytes = std::move(text);
  return part;
}

ContentPart ContentPart::image(std::string bytes, std::string mime) {
  ContentPart part;
  part.is_image = true;
  part.text_or_bytes = std::move(bytes);
  part.mime = std::move(mime);
  return part;
}

json user_message(const std::vector<ContentPart>& parts) {
  json content = json::array();
  for (size_t i = 0; i < parts.size(); ++i) {
    const ContentPart& part = parts[i];
    if (!part.is_image) {
      content.push_back({{"type", "text"}, {"text", part.text_or_bytes}});
      continue;
    }
    const std::string field = "user part " + std::to_string(i);
    if (part.mime != "image/png" && part.mime != "image/jpeg" && part.mime != "image/webp") {
      throw Error(ErrorKind::BadArgument,
                  field + ": image mime type must be image/png, image/jpeg or image/webp, got '" +
                      part.mime + "'");
    }
    if (part.text_or_bytes.empty()) {
      throw Error(ErrorKind::BadArgument, field + ": image is empty");
    }
    const std::string url =
        "data:" + part.mime + ";base64," + base64_encode(part.text_or_bytes);
    content.push_back({{"type", "image_url"}, {"image_url", {{"url", url}}}});
  }
  return {{"role", "user"}, {"content", content}};
}

json assistant_tool_calls_message(const std::vector<ToolCall>& calls, const std::string& text) {
  json tool_calls = json::array();
  for (const ToolCall& call : calls) {
    // OpenAI requires arguments as a JSON string here, whatever the model sent.
    tool_calls.push_back({{"id", call.id},
                          {"type", "function"},
                          {"function", {{"name", call.name}, {"arguments", call.arguments.dump()}}}});
  }
  json message = {{"role", "assistant"}, {"tool_calls", tool_calls}};
  message["content"] = text.empty() ? json(nullptr) : json(text);
  return message;
}

json tool_result_message(const std::string& tool_call_id, const std::string& content) {
  return {{"role", "tool"}, {"tool_call_id", tool_call_id}, {"content", content}};
}

namespace detail {
namespace {

// Upstream text quoted in a message: enough to recognise, never megabytes.
std::string shortened(const std::string& text) {
  constexpr size_t kShown = 300;
  return text.size() > kShown ? text.substr(0, kShown) + "..." : text;
}

}  // namespace


int count_images(const json& messages) {
  int images = 0;
  for (const json& message : messages) {
    if (!message.is_object()) continue;
    const auto content = message.find("content");
    if (content == message.end() || !content->is_array()) continue;
    for (const json& part : *content) {
      if (part.is_object() && part.value("type", "") == "image_url") ++images;
    }
  }
  return images;
}

UpstreamError upstream_error(const std::string& body, const json_input::Limits& limits) {
  json parsed;
  try {
    parsed = json_input::parse(body, limits);
  } catch (const json_input::InputError&) {
    // Not JSON we accept: the (shortened) body below says what it was.
  }
  const auto text_of = [](const json& object, const char* key) {
    const auto it = object.find(key);
    if (it == object.end()) return std::string();
    if (it->is_string()) return shortened(it->get<std::string>());
    return it->is_number_integer() ? std::to_string(it->get<long long>()) : std::string();
  };
  if (parsed.is_object()) {
    const auto error = parsed.find("error");
    if (error != parsed.end() && error->is_object() && error->contains("message") &&
        (*error)["message"].is_string()) {
      std::string type = text_of(*error, "type");
      return {(*error)["message"].get<std::string>(), type.empty() ? text_of(*error, "code") : type};
    }
    if (error != parsed.end() && error->is_string()) return {error->get<std::string>(), ""};  // older llama.cpp
    const auto message = parsed.find("message");
    if (message != parsed.end() && message->is_string()) {
      return {message->get<std::string>(), text_of(parsed, "type")};
    }
  }
  return {shortened(body), ""};
}

SplitText split_reasoning(const std::string& text, bool lone_close_ends_reasoning) {
  static const std::string kOpen = "<think>", kClose = "</think>";
  SplitText split;
  std::string& out = split.answer;
  size_t at = 0;
  for (;;) {
    const size_t open = text.find(kOpen, at);
    if (open == std::string::npos) {
      out.append(text, at, std::string::npos);
      break;
    }
    out.append(text, at, open - at);
    const size_t close = text.find(kClose, open + kOpen.size());
    const size_t thought_end = close == std::string::npos ? text.size() : close;
    split.reasoning.append(text, open + kOpen.size(), thought_end - open - kOpen.size());
    if (close == std::string::npos) break;
    at = close + kClose.size();
  }
  if (lone_close_ends_reasoning) {
    if (const size_t close = out.find(kClose); close != std::string::npos) {
      split.reasoning.insert(0, out, 0, close);
      out.erase(0, close + kClose.size());
    }
  }
  // A model that thought first usually starts its answer on a new line.
  const size_t first = out.find_first_not_of(" \t\r\n");
  out = first == std::string::npos ? std::string() : out.substr(first);
  return split;
}

namespace {

[[noreturn]] void malformed(const std::string& endpoint, const std::string& why) {
  throw Error(ErrorKind::Upstream, "malformed reply from " + endpoint + ": " + why,
              {{"endpoint", endpoint}});
}

// Content is a string in OpenAI's replies, but some servers return an array
// of text parts; null when the model only called tools.
std::string content_text(const json& content, const std::string& endpoint) {
  if (content.is_null()) return "";
  if (content.is_string()) return content.get<std::string>();
  if (content.is_array()) {
    std::string text;
    for (const json& part : content) {
      if (part.is_object() && part.value("type", "") == "text" && part.contains("text") &&
          part["text"].is_string()) {
        text += part["text"].get<std::string>();
      }
    }
    return text;
  }
  malformed(endpoint, "choices[0].message.content is neither a string nor null");
}

// llama.cpp and OpenAI send arguments as a JSON string, some vLLM and Ollama
// versions as an object; either way the caller gets an object.
// The string form goes through the one reader like the reply itself.
json tool_arguments(const json& arguments, const std::string& where, const std::string& endpoint,
                    const json_input::Limits& limits) {
  if (arguments.is_null()) return json::object();
  if (arguments.is_object()) return arguments;
  if (!arguments.is_string()) malformed(endpoint, where + " is neither a string nor an object");
  const std::string& text = arguments.get_ref<const std::string&>();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  json parsed;
  try {
    parsed = json_input::parse(text, limits);
  } catch (const json_input::InputError& e) {
    malformed(endpoint, where + " (a JSON string) at " + e.where() + ": " + e.problem());
  }
  if (!parsed.is_object()) malformed(endpoint, where + " is not a JSON object: " + shortened(text));
  return parsed;
}

std::optional<long> token_count(const json& usage, const char* key) {
  if (!usage.is_object() || !usage.contains(key) || !usage[key].is_number_integer()) {
    return std::nullopt;
  }
  return usage[key].get<long>();
}

}  // namespace

json parse_body(const std::string& body, const std::string& endpoint, const json_input::Limits& limits) {
  try {
    return json_input::parse(body, limits);
  } catch (const json_input::InputError& e) {
    malformed(endpoint, "body at " + e.where() + ": " + e.problem());
  }
}

void read_completion(const json& parsed, const std::string& endpoint, const Dialect& dialect, ChatReply& reply,
                     const json_input::Limits& limits) {
  if (!parsed.is_object()) malformed(endpoint, "body is not a JSON object");
  const auto choices = parsed.find("choices");
  if (choices == parsed.end() || !choices->is_array() || choices->empty()) {
    malformed(endpoint, "no choices");
  }
  const json& choice = (*choices)[0];
  if (!choice.is_object() || !choice.contains("message") || !choice["message"].is_object()) {
    malformed(endpoint, "choices[0].message is missing");
  }
  const json& message = choice["message"];
  SplitText split =
      split_reasoning(content_text(message.value("content", json(nullptr)), endpoint), dialect.lone_close_ends_reasoning);
  reply.text = std::move(split.answer);
  reply.reasoning = std::move(split.reasoning);
  for (const std::string& field : dialect.reasoning_fields) {
    const auto it = message.find(field);
    if (it != message.end() && it->is_string() && !it->get_ref<const std::string&>().empty()) {
      reply.reasoning = it->get<std::string>() + reply.reasoning;
      break;
    }
  }

  reply.tool_calls.clear();
  if (message.contains("tool_calls") && !message["tool_calls"].is_null()) {
    const json& calls = message["tool_calls"];
    if (!calls.is_array()) malformed(endpoint, "choices[0].message.tool_calls is not an array");
    for (size_t i = 0; i < calls.size(); ++i) {
      const std::string where = "tool_calls[" + std::to_string(i) + "]";
      const json& call = calls[i];
      if (!call.is_object() || !call.contains("function") || !call["function"].is_object()) {
        malformed(endpoint, where + ".function is missing");
      }
      const json& function = call["function"];
      if (!function.contains("name") || !function["name"].is_string()) {
        malformed(endpoint, where + ".function.name is missing");
      }
      ToolCall tool_call;
      // Ollama omits ids; the caller still needs one for the tool message.
      tool_call.id = call.contains("id") && call["id"].is_string()
                         ? call["id"].get<std::string>()
                         : "call_" + std::to_string(i);
      tool_call.name = function["name"].get<std::string>();
      tool_call.arguments = tool_arguments(function.value("arguments", json(nullptr)),
                                           where + ".function.arguments", endpoint, limits);
      reply.tool_calls.push_back(std::move(tool_call));
    }
  }
  const auto finish = choice.find("finish_reason");
  reply.finish_reason = finish != choice.end() && finish->is_string() ? finish->get<std::string>()
                                                                      : "";
  reply.model = parsed.contains("model") && parsed["model"].is_string()
                    ? parsed["model"].get<std::string>()
                    : "";
  const json usage = parsed.value("usage", json(nullptr));
  reply.prompt_tokens = token_count(usage, "prompt_tokens");
  reply.completion_tokens = token_count(usage, "completion_tokens");
}

}  // namespace detail
}  // namespace graft::model
