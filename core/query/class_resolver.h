// Private to core/query: turns phrases of a question into Mentions resolved
// against one scene's classes and rooms (rules in query.h).
#pragma once

#include <string>
#include <vector>

#include "query/query.h"
#include "query/text_pattern.h"

namespace graft::query::detail {

class ClassResolver {
 public:
  ClassResolver(const scene::Scene& scene, const std::string& text, const std::vector<Token>& tokens);

  // The mention written as tokens[span], qualifiers ("on the shelf") split off.
  Mention mention(Span span) const;
  // A list "a, b and c" (also "or", ";", "/", "then") as mentions, in order.
  std::vector<Mention> mentions(Span span) const;
  // A mention of free text outside the question (an option's text).
  Mention mention_of(const std::string& phrase) const;
  // Attaches a qualifier written apart from the phrase ("how many chairs are
  // | in the kitchen", "what color table is | on the left side of the cabinet").
  // Returns false, leaving the mention alone, when the span does not start with
  // a spatial relation; scene-wide ones ("in this room") are dropped.
  bool qualify(Mention& mention, Span qualifier) const;
  // Both name the same object: the same class keys, or the same folded words.
  bool same_object(const Mention& a, const Mention& b) const;

 private:
  Mention build(const std::vector<Token>& tokens, const std::string& text, Span span, int depth) const;
  void resolve_words(Mention& mention, const std::vector<std::string>& words) const;
  bool names_room(Mention& mention, const std::string& folded) const;
  // Fills instance_ids, narrowed by the qualifier when it decides (query.h).
  void list_instances(Mention& mention) const;

  const scene::Scene& scene_;
  const std::string& text_;
  const std::vector<Token>& tokens_;
  // Words in the longest class key or synonym of the scene: no longer suffix
  // of a phrase can name a class, so rule 4 tries no longer ones (this keeps
  // a 30 KB option linear).
  size_t longest_name_words_ = 0;
};

}  // namespace graft::query::detail
