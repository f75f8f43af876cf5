// Arbitrary input never crashes the parser: random bytes and random salads of
// question words either parse or throw graft::Error with a 400 or 422 kind.
#include <gtest/gtest.h>

#include <random>

#include "labelled_scene.h"
#include "query/query.h"
#include "wire/wire.h"

using namespace graft;

namespace {

const scene::Scene& fuzz_scene() {
  static const scene::Scene scene =
      graft::testing::labelled_scene("fuzz", {"chair", "sofa", "tv", "trash bin", "table", "lamp", "refrigerator"});
  return scene;
}

// Parses and reports whether it threw; any other exception fails the test.
bool parses(const std::string& question, const std::vector<std::string>& options) {
  try {
    const auto parsed = query::parse_question(question, options, fuzz_scene());
    wire::to_json(parsed).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return true;
  } catch (const Error& error) {
    EXPECT_TRUE(error.kind() == ErrorKind::Unparseable || error.kind() == ErrorKind::BadArgument)
        << error.what();
    return false;
  }
}

}  // namespace

TEST(Fuzz, RandomBytesNeverCrash) {
  std::mt19937 random(12345);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 700);
  for (int round = 0; round < 3000; ++round) {
    std::string text(static_cast<size_t>(length(random)), '\0');
    for (auto& c : text) c = static_cast<char>(byte(random));
    parses(text, {});
  }
}

// Word salads from the question vocabulary reach deep into the patterns
// (partial routes, directions without targets, lists without items).
TEST(Fuzz, RandomQuestionWordSaladsNeverCrash) {
  const std::vector<std::string> words = {
      "how", "many", "chairs", "are", "in", "this", "room", "?", ",", ".", ":", "(", ")", "[", "]", "please",
      "fill", "which", "closest", "farthest", "to", "the", "sofa", "tv", "and", "or", "distance", "between",
      "if", "i", "am", "standing", "by", "facing", "is", "my", "left", "right", "back", "front-left",
      "robot", "beginning", "at", "with", "your", "navigate", "go", "forward", "until", "past", "turn",
      "1", "2", "appearance", "order", "of", "categories", "what", "color", "where", "size", "longest",
      "dimension", "fridge", "kitchen", "counter", "on", "top", "that", "behind", "wall", "away", "from"};
  std::mt19937 random(777);
  std::uniform_int_distribution<size_t> pick(0, words.size() - 1), length(1, 120);
  int parsed = 0;
  for (int round = 0; round < 4000; ++round) {
    std::string text;
    for (size_t n = length(random); n > 0; --n) text += words[pick(random)] + " ";
    std::vector<std::string> options;
    for (int k = static_cast<int>(random() % 4); k > 0; --k) options.push_back(words[pick(random)]);
    parsed += parses(text, options);
  }
  // Some salads do form questions; the point is that none of them crashed.
  EXPECT_GT(parsed, 0);
}
