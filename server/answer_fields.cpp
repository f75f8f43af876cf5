#include "answer_fields.h"

#include <limits>

namespace graft::server {

const std::vector<std::string_view>& answer_field_names() {
  static const std::vector<std::string_view> names = {"options", "backbone", "routing",
                                                       "method",  "k",        "include_evidence"};
  return names;
}

void read_answer_fields(const json_input::Reader& fields, answer::AnswerRequest& request) {
  if (const auto v = fields.optional("backbone")) request.backbone = v->nonempty_string();
  if (const auto v = fields.optional("routing")) request.routing = v->nonempty_string();
  if (const auto v = fields.optional("method")) request.method = v->nonempty_string();
  request.options = fields.optional_nonempty_strings("options");
  // The orchestrator checks k against its own bound; here it only must fit an int.
  if (const auto v = fields.optional("k"))
    request.k = static_cast<int>(v->integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  if (const auto v = fields.optional("include_evidence")) request.include_evidence = v->boolean();
}

}  // namespace graft::server
