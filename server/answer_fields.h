// The parts of an answer request besides its scene and question (options,
// backbone, routing, method, k, include_evidence), read one way for
// POST /v1/answer and for the `graft` extension of POST /v1/chat/completions,
// so both refuse the same values with the same JSON pointers.
#pragma once

#include <string_view>
#include <vector>

#include "answer/answer.h"
#include "common/json_input.h"

namespace graft::server {

// The member names read_answer_fields reads.
const std::vector<std::string_view>& answer_field_names();

// Reads the members of `fields` named by answer_field_names() into `request`;
// members `fields` may hold besides them are the caller's to check.
void read_answer_fields(const json_input::Reader& fields, answer::AnswerRequest& request);

}  // namespace graft::server
