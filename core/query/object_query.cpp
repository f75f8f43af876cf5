// Open object questions, ScanQA's "Object" and "Other" classes: "What is on
// the desk?", "Which chair is next to the bed?", "What is in the corner by the
// curtains?". Tried after every other family, so a question that reads as a
// count, a size, an attribute or a location is one of those. The answer is a
// short phrase read from the frames that show the objects the question names.
//
// Rules:
//  1. The question opens with "what" or "which" (a leading "the"/"in the"
//     clause is not skipped: ScanQA words its questions wh-first).
//  2. Every object the text names is found by scanning it left to right: at
//     each word the longest run of 1-3 words that resolves to a scene class
//     (query.h rules 1-5) is taken and the scan resumes after it. The first is
//     the target; all are listed in `categories`, in the question's order,
//     without repeats.
//  3. A question naming no object of the scene is not this family.
#include <algorithm>

#include "query/parsing.h"

namespace graft::query::detail {
namespace {

constexpr size_t kLongestName = 3;  // words

bool opens_with_wh(const std::vector<Token>& tokens) {
  return !tokens.empty() && (tokens[0].text == "what" || tokens[0].text == "which");
}

bool all_words(const std::vector<Token>& tokens, Span span) {
  for (size_t i = span.begin; i < span.end; ++i) {
    if (!tokens[i].is_word()) return false;
  }
  return true;
}

// The longest resolvable run starting at `begin`, or nothing.
std::optional<Mention> object_at(const std::vector<Token>& tokens, const ClassResolver& resolver, size_t begin,
                                 size_t& length) {
  for (length = std::min(kLongestName, tokens.size() - begin); length > 0; --length) {
    const Span span{begin, begin + length};
    if (!all_words(tokens, span)) continue;
    Mention mention = resolver.mention(span);
    // Only the words themselves: a qualifier split off the span is scanned on its own.
    if (mention.resolved() && !mention.reference) return mention;
  }
  return std::nullopt;
}

}  // namespace

bool parse_object_query(const std::vector<Token>& tokens, const ClassResolver& resolver, ParsedQuestion& parsed) {
  if (!opens_with_wh(tokens)) return false;
  std::vector<Mention> objects;
  for (size_t i = 1; i < tokens.size();) {
    size_t length = 0;
    auto mention = object_at(tokens, resolver, i, length);
    if (!mention) {
      ++i;
      continue;
    }
    i += length;
    const bool repeated = std::any_of(objects.begin(), objects.end(),
                                      [&](const Mention& m) { return resolver.same_object(m, *mention); });
    if (!repeated) objects.push_back(std::move(*mention));
  }
  if (objects.empty()) return false;
  parsed.family = Family::ObjectQuery;
  parsed.target = objects.front();
  parsed.categories = std::move(objects);
  return true;
}

}  // namespace graft::query::detail
