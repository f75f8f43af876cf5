// The question parser: query::parse_question over the bundled sample scene.
//
// Input: the question, then one option per line ("A. left"). Checked: it
// either parses or throws graft::Error with a 400 or 422 kind (any other
// exception escapes and is a crash); a parsed question keeps every option and
// resolves mentions only to classes the scene has; its JSON dumps.
#include "fuzz_support.h"
#include "query/query.h"
#include "wire/wire.h"

using namespace graft;
using graft::fuzz::fail;

namespace {

void check_mention(const query::Mention& mention, const scene::Scene& scene) {
  for (const std::string& key : mention.class_keys) {
    if (!scene.class_index().count(key)) fail("mention resolved to class '" + key + "' the scene lacks");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const scene::Scene& scene = fuzz::sample_scene();
  std::vector<std::string> lines = fuzz::split_lines(fuzz::as_text(data, size), 9);
  const std::string question = lines.front();
  lines.erase(lines.begin());
  try {
    const query::ParsedQuestion parsed = query::parse_question(question, lines, scene);
    if (parsed.options.size() != lines.size()) fail("options were lost or invented");
    for (const query::Mention* mention : parsed.mentions()) check_mention(*mention, scene);
    wire::to_json(parsed).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadArgument && e.kind() != ErrorKind::Unparseable)
      fail(std::string("unexpected error kind: ") + e.what());
  }
  return 0;
}
