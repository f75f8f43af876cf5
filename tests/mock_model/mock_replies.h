// What the mock model server says: validation of incoming chat requests as a
// strict OpenAI-compatible server would do it, validation of scripted
// replies, and the JSON bodies it answers with. No HTTP in here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mock_model {

// "" when `body` is a valid chat-completions request, else the problem
// naming its JSON path (e.g. "messages[2].tool_call_id is required").
std::string chat_request_problem(const nlohmann::json& body);

// The same for Ollama's native /api/chat request (string content, base64
// `images` without a data: prefix, tool-call arguments as objects, `options`).
std::string ollama_request_problem(const nlohmann::json& body);

// "" when `item` is a valid script item, else the problem; `where` names it.
std::string script_item_problem(const nlohmann::json& item, const std::string& where);

// The chat.completion body for a reply item ({"text"} and/or {"tool_call"}).
nlohmann::json completion_body(const nlohmann::json& item, const nlohmann::json& request, long seq);

// Ollama's native /api/chat reply for a reply item.
nlohmann::json ollama_chat_body(const nlohmann::json& item, const nlohmann::json& request);

// An error body in the OpenAI shape or vLLM's older flat shape.
nlohmann::json error_body(int status, const std::string& message, const std::string& shape);

// Number of image_url parts in a request's messages.
int image_count(const nlohmann::json& request);

}  // namespace mock_model
