// PTB-style tokenisation: each rule of ptb_tokenizer.h on a sentence that needs it.
#include <gtest/gtest.h>

#include <string>

#include "metrics/ptb_tokenizer.h"

namespace graft::metrics {
namespace {

TEST(PtbTokenizer, LowerCasesAndDropsTheToolkitsPunctuation) {
  EXPECT_EQ(ptb_tokenized("The Brown chair, by the TABLE."), "the brown chair by the table");
  EXPECT_EQ(ptb_tokenized("What?! (left) [right] {up} ; : ... -- -"), "what left right up");
  EXPECT_EQ(ptb_tokenized("\"quoted\" `word' ''x''"), "quoted word x");
  EXPECT_EQ(ptb_tokenized(""), "");
  EXPECT_EQ(ptb_tokenized("  \t\n "), "");
}

TEST(PtbTokenizer, SplitsCliticsTheTreebankWay) {
  EXPECT_EQ(ptb_tokenized("it's"), "it 's");
  EXPECT_EQ(ptb_tokenized("don't"), "do n't");
  EXPECT_EQ(ptb_tokenized("Can't"), "ca n't");
  EXPECT_EQ(ptb_tokenized("won't"), "wo n't");
  EXPECT_EQ(ptb_tokenized("we'll they're I'm you've he'd"), "we 'll they 're i 'm you 've he 'd");
  EXPECT_EQ(ptb_tokenized("cannot"), "can not");
  // A possessive plural's apostrophe is a quote token, dropped.
  EXPECT_EQ(ptb_tokenized("the dogs' bowl"), "the dogs bowl");
  // The curly apostrophe splits like the straight one.
  EXPECT_EQ(ptb_tokenized("it\xE2\x80\x99s"), "it 's");
}

TEST(PtbTokenizer, KeepsCompoundsNumbersAndSymbols) {
  EXPECT_EQ(ptb_tokenized("t-shirt and/or 2.5 m, 1,000 chairs"), "t-shirt and/or 2.5 m 1,000 chairs");
  EXPECT_EQ(ptb_tokenized("50% $3 a&b"), "50 % $ 3 a & b");
  EXPECT_EQ(ptb_tokenized("end-"), "end");
  EXPECT_EQ(ptb_tokenized("caf\xC3\xA9 chair"), "caf\xC3\xA9 chair");
}

TEST(PtbTokenizer, IsLinearOnHostileInput) {
  // A megabyte of apostrophes and hyphens: one pass, no backtracking.
  const std::string hostile(1 << 20, '\'');
  EXPECT_EQ(ptb_tokenized(hostile), "");
  std::string mixed;
  for (int i = 0; i < 100000; ++i) mixed += "a'-";
  EXPECT_EQ(ptb_tokenize(mixed).size(), 100000u);
}

}  // namespace
}  // namespace graft::metrics
