#include "query/class_resolver.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include "geometry/geometry.h"

namespace graft::query::detail {
namespace {

using scene::ClassVocabulary;

bool one_of(const std::string& word, std::initializer_list<const char*> words) {
  for (const char* candidate : words) {
    if (word == candidate) return true;
  }
  return false;
}

bool is_determiner(const std::string& word) {
  return one_of(word, {"the", "a", "an", "this", "that", "these", "those", "my", "your", "our", "his",
                       "her", "its", "their", "some", "any", "each", "every", "all", "both", "of"});
}

// Words people append to an object phrase that do not name the object.
bool is_filler(const std::string& word) {
  return one_of(word, {"located", "placed", "situated", "positioned", "there", "here", "exactly"});
}

struct RelationMarker {
  std::vector<std::string> words;
  const char* relation;
};

// Spatial qualifiers, longest first so "in front of" wins over "in".
const std::vector<RelationMarker>& relation_markers() {
  static const std::vector<RelationMarker> markers = {
      {{"on", "the", "left", "side", "of"}, "left_of"}, {{"on", "the", "right", "side", "of"}, "right_of"},
      {{"to", "the", "left", "side", "of"}, "left_of"}, {{"to", "the", "right", "side", "of"}, "right_of"},
      {{"on", "the", "left", "of"}, "left_of"},  {{"on", "the", "right", "of"}, "right_of"},
      {{"to", "the", "left", "of"}, "left_of"},  {{"to", "the", "right", "of"}, "right_of"},
      {{"on", "top", "of"}, "on"},               {{"in", "front", "of"}, "in_front_of"},
      {{"across", "from"}, "across_from"},       {{"next", "to"}, "next_to"},
      {{"close", "to"}, "near"},                 {{"left", "of"}, "left_of"},
      {{"right", "of"}, "right_of"},             {{"closest", "to"}, "closest"},
      {{"nearest", "to"}, "closest"},            {{"farthest", "from"}, "farthest"},
      {{"furthest", "from"}, "farthest"},        {{"on"}, "on"},
      {{"nearby"}, "near"},                      {{"near"}, "near"},
      {{"beside"}, "next_to"},                   {{"by"}, "near"},
      {{"behind"}, "behind"},                    {{"under"}, "under"},
      {{"underneath"}, "under"},                 {{"beneath"}, "under"},
      {{"below"}, "under"},                      {{"above"}, "above"},
      {{"over"}, "above"},                       {{"inside"}, "in"},
      {{"within"}, "in"},                        {{"in"}, "in"},
      {{"at"}, "at"},                            {{"against"}, "against"},
      {{"along"}, "along"},                      {{"opposite"}, "across_from"},
      {{"between"}, "between"},                  {{"with"}, "with"},
  };
  return markers;
}

// "X with a mirror on top of that": the mirror is on X, so X is under it.
const std::vector<std::vector<std::string>>& on_top_tails() {
  static const std::vector<std::vector<std::string>> tails = {
      {"on", "top", "of", "that"}, {"on", "top", "of", "it"}, {"on", "top", "of", "this"},
      {"on", "top", "of", "them"}, {"on", "top"},             {"on", "it"},
  };
  return tails;
}

// "in this room", "in the video": the whole scene, not a qualifier.
bool is_scene_wide(const Mention& reference) {
  const std::string folded = ClassVocabulary::fold_spelling(reference.head);
  return one_of(folded, {"room", "scene", "video", "space", "house", "apartment", "combined space"});
}

// Boxes closer than this are one object listed twice (VSI-Bench's meta repeats
// some boxes verbatim).
constexpr double kSameInstanceM = 0.01;
// A nearness or contact relation picks the nearest instance only when the next
// one is at least this much farther from the reference (surface to surface).
constexpr double kClearlyNearerM = 0.25;

// Relations whose meaning is "touching or close to" the reference.
bool is_nearness(const std::string& relation) {
  return one_of(relation, {"near", "next_to", "at", "on", "under", "above", "against", "with", "closest"});
}

std::string last_word(const std::string& folded) {
  const size_t space = folded.rfind(' ');
  return space == std::string::npos ? folded : folded.substr(space + 1);
}

std::vector<std::string> split_words(const std::string& folded) {
  std::vector<std::string> words;
  size_t start = 0;
  while (start <= folded.size()) {
    const size_t space = folded.find(' ', start);
    const size_t end = space == std::string::npos ? folded.size() : space;
    if (end > start) words.push_back(folded.substr(start, end - start));
    if (space == std::string::npos) break;
    start = space + 1;
  }
  return words;
}

std::string join_words(const std::vector<std::string>& words, size_t begin, size_t end) {
  std::string joined;
  for (size_t i = begin; i < end; ++i) {
    if (!joined.empty()) joined.push_back(' ');
    joined += words[i];
  }
  return joined;
}

bool starts_with(const std::vector<std::string>& words, size_t at, const std::vector<std::string>& prefix) {
  // Written so that an `at` past the end (a caller's size_t underflow) cannot wrap around.
  if (at > words.size() || prefix.size() > words.size() - at) return false;
  return std::equal(prefix.begin(), prefix.end(), words.begin() + static_cast<std::ptrdiff_t>(at));
}

}  // namespace

ClassResolver::ClassResolver(const scene::Scene& scene, const std::string& text,
                             const std::vector<Token>& tokens)
    : scene_(scene), text_(text), tokens_(tokens) {
  const auto words_in = [](const std::string& folded) {
    return static_cast<size_t>(std::count(folded.begin(), folded.end(), ' ')) + 1;
  };
  for (const auto& entry : scene_.class_index()) longest_name_words_ = std::max(longest_name_words_, words_in(entry.first));
  if (scene_.vocabulary()) {
    for (const auto& [alias, canonical] : scene_.vocabulary()->synonyms()) {
      longest_name_words_ = std::max({longest_name_words_, words_in(alias), words_in(canonical)});
    }
  }
}

Mention ClassResolver::mention(Span span) const { return build(tokens_, text_, span, 0); }

Mention ClassResolver::mention_of(const std::string& phrase) const {
  const std::vector<Token> tokens = tokenize(phrase);
  return build(tokens, phrase, Span{0, tokens.size()}, 0);
}

std::vector<Mention> ClassResolver::mentions(Span span) const {
  std::vector<Mention> list;
  size_t part_begin = span.begin;
  for (size_t i = span.begin; i <= span.end; ++i) {
    const bool separator =
        i == span.end || one_of(tokens_[i].text, {",", "and", "or", "&", ";", "/", "then"});
    if (!separator) continue;
    if (i > part_begin) list.push_back(mention(Span{part_begin, i}));
    part_begin = i + 1;
  }
  return list;
}

Mention ClassResolver::build(const std::vector<Token>& tokens, const std::string& text, Span span,
                             int depth) const {
  Mention mention;
  mention.phrase = original_text(text, tokens, span);
  // The word tokens of the phrase (an option's text may carry stray punctuation).
  std::vector<size_t> positions;
  for (size_t i = span.begin; i < span.end; ++i) {
    if (tokens[i].is_word()) positions.push_back(i);
  }
  size_t first = 0, last = positions.size();
  while (last - first > 1 && is_determiner(tokens[positions[first]].text)) ++first;
  while (last - first > 1 && is_filler(tokens[positions[last - 1]].text)) --last;
  std::vector<std::string> words;
  for (size_t k = first; k < last; ++k) words.push_back(tokens[positions[k]].text);
  if (words.empty()) return mention;

  // A class whose name holds a qualifier word must still match as a whole.
  const std::string whole = join_words(words, 0, words.size());
  if (!scene_.resolve_class_keys(whole).empty()) {
    mention.head = whole;
    resolve_words(mention, words);
    list_instances(mention);
    return mention;
  }
  // Qualifiers refer to other objects ("on the open shelving"); nesting is
  // capped because real phrases qualify at most twice.
  for (size_t i = 1; depth < 2 && i + 1 < words.size(); ++i) {
    for (const auto& marker : relation_markers()) {
      if (!starts_with(words, i, marker.words) || i + marker.words.size() >= words.size()) continue;
      std::string relation = marker.relation;
      size_t reference_end = last;
      if (relation == "with") {
        for (const auto& tail : on_top_tails()) {
          const size_t tail_start = words.size() - tail.size();
          if (tail_start > i + 1 && starts_with(words, tail_start, tail)) {
            relation = "under";
            reference_end = first + tail_start;
            break;
          }
        }
      }
      const std::vector<std::string> head(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(i));
      mention.head = join_words(head, 0, head.size());
      resolve_words(mention, head);
      const size_t reference_begin = first + i + marker.words.size();
      const Mention reference =
          build(tokens, text,
                Span{positions[reference_begin], positions[reference_end - 1] + 1}, depth + 1);
      if (!((relation == "in" || relation == "at") && is_scene_wide(reference))) {
        mention.relation = relation;
        mention.reference = std::make_shared<const Mention>(reference);
      }
      list_instances(mention);
      return mention;
    }
  }
  mention.head = whole;
  resolve_words(mention, words);
  list_instances(mention);
  return mention;
}

void ClassResolver::list_instances(Mention& mention) const {
  std::vector<const scene::ObjectNode*> distinct;
  for (const auto& key : mention.class_keys) {
    const auto found = scene_.class_index().find(key);
    if (found == scene_.class_index().end()) continue;
    for (const size_t position : found->second) {
      const scene::ObjectNode& object = scene_.objects()[position];
      const bool repeated = std::any_of(distinct.begin(), distinct.end(), [&](const scene::ObjectNode* o) {
        return (o->box.center - object.box.center).norm() < kSameInstanceM;
      });
      if (!repeated) distinct.push_back(&object);
    }
  }
  mention.instance_ids.clear();
  for (const auto* o : distinct) mention.instance_ids.push_back(o->id);
  if (distinct.size() < 2 || !mention.reference) return;
  const Mention& reference = *mention.reference;
  const std::string qualifier = mention.relation + " '" + reference.phrase + "'";

  // "in the kitchen": the one instance inside that room.
  if (!reference.room_id.empty() && (mention.relation == "in" || mention.relation == "at")) {
    std::vector<const scene::ObjectNode*> inside;
    for (const auto* o : distinct) {
      if (o->room_id == reference.room_id) inside.push_back(o);
    }
    if (inside.size() == 1) {
      mention.instance_ids = {inside.front()->id};
      mention.picked_by = qualifier;
    }
    return;
  }
  const bool farthest = mention.relation == "farthest";
  if (reference.instance_ids.size() != 1 || !(farthest || is_nearness(mention.relation))) return;
  const scene::ObjectNode& anchor = scene_.get_object(reference.instance_ids.front());
  // Instances ordered by surface distance to the reference, the chosen end first.
  std::vector<std::pair<double, const scene::ObjectNode*>> ranked;
  for (const auto* o : distinct) {
    if (o == &anchor) continue;
    ranked.emplace_back(geometry::box_distance(o->box, anchor.box).distance, o);
  }
  if (ranked.size() < 2) return;
  std::sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
    return farthest ? a.first > b.first : a.first < b.first;
  });
  const double margin = std::fabs(ranked[1].first - ranked[0].first);
  // "closest"/"farthest" only need a strict winner; plain nearness a clear one.
  const double needed = mention.relation == "closest" || farthest ? kSameInstanceM : kClearlyNearerM;
  if (margin < needed) return;
  mention.instance_ids = {ranked.front().second->id};
  mention.picked_by = qualifier;
}

bool ClassResolver::names_room(Mention& mention, const std::string& folded) const {
  for (const auto& room : scene_.rooms()) {
    if (ClassVocabulary::fold_spelling(room.label) == folded || ClassVocabulary::fold_spelling(room.id) == folded) {
      mention.room_id = room.id;
      mention.match = MatchRule::Room;
      return true;
    }
  }
  return false;
}

void ClassResolver::resolve_words(Mention& mention, const std::vector<std::string>& words) const {
  const std::string folded = ClassVocabulary::fold_spelling(join_words(words, 0, words.size()));
  if (folded.empty()) return;
  const auto accept = [&](const std::string& name, std::vector<std::string> keys, MatchRule rule) {
    mention.class_name = keys.size() == 1 ? keys.front() : name;
    mention.class_keys = std::move(keys);
    mention.match = rule;
  };
  // Rules 1-2: the whole words, by folded spelling or through a synonym.
  std::vector<std::string> keys = scene_.resolve_class_keys(folded);
  if (!keys.empty()) {
    const bool spelled = keys.size() == 1 && keys.front() == folded;
    accept(folded, std::move(keys), spelled ? MatchRule::Exact : MatchRule::Synonym);
    return;
  }
  // Rule 3: a room of the scene.
  if (names_room(mention, folded)) return;
  // Rule 4: the longest class name ending the words ("kitchen counter" -> "counter").
  const std::vector<std::string> folded_words = split_words(folded);
  for (size_t length = std::min(folded_words.size() - 1, longest_name_words_); length >= 1; --length) {
    const std::string suffix = join_words(folded_words, folded_words.size() - length, folded_words.size());
    keys = scene_.resolve_class_keys(suffix);
    if (!keys.empty()) {
      accept(suffix, std::move(keys), MatchRule::Suffix);
      return;
    }
  }
  // Rule 5: the head noun shared with exactly one class ("disposal bin" -> "trash bin").
  const std::string head_noun = folded_words.back();
  std::set<std::string> sharing;
  for (const auto& entry : scene_.class_index()) {
    if (last_word(entry.first) == head_noun) sharing.insert(entry.first);
  }
  if (scene_.vocabulary()) {
    for (const auto& [alias, canonical] : scene_.vocabulary()->synonyms()) {
      if (last_word(alias) != head_noun) continue;
      for (auto& key : scene_.resolve_class_keys(alias)) sharing.insert(key);
    }
  }
  if (sharing.empty()) return;
  std::set<std::string> canonical_names;
  for (const auto& key : sharing) {
    canonical_names.insert(scene_.vocabulary() ? scene_.vocabulary()->fold(key) : key);
  }
  if (canonical_names.size() == 1) {
    accept(*sharing.begin(), {sharing.begin(), sharing.end()}, MatchRule::HeadNoun);
  } else {
    mention.ambiguous.assign(sharing.begin(), sharing.end());
  }
}

bool ClassResolver::qualify(Mention& mention, Span qualifier) const {
  std::vector<std::string> words;
  for (size_t i = qualifier.begin; i < qualifier.end; ++i) words.push_back(tokens_[i].text);
  for (const auto& marker : relation_markers()) {
    if (!starts_with(words, 0, marker.words) || marker.words.size() >= words.size()) continue;
    const Mention reference =
        build(tokens_, text_, Span{qualifier.begin + marker.words.size(), qualifier.end}, 1);
    if (is_scene_wide(reference)) return true;
    mention.relation = marker.relation;
    mention.reference = std::make_shared<const Mention>(reference);
    list_instances(mention);
    return true;
  }
  return false;
}

bool ClassResolver::same_object(const Mention& a, const Mention& b) const {
  if (a.resolved() && b.resolved()) return a.class_keys == b.class_keys;
  return !a.head.empty() && ClassVocabulary::fold_spelling(a.head) == ClassVocabulary::fold_spelling(b.head);
}

}  // namespace graft::query::detail
