#include <gtest/gtest.h>

#include "answer/answer.h"

using graft::answer::normalize_choice;
using graft::answer::normalize_number;

namespace {

const std::vector<std::string> kDirections = {"A. front-left", "B. front-right", "C. back-left",
                                              "D. back-right"};
const std::vector<std::string> kObjects = {"A. counter", "B. towel", "C. chair", "D. pillow"};

}  // namespace

TEST(NormalizeChoice, BareLetterInEveryCommonWrapping) {
  for (const std::string reply : {"B", "B.", "(B)", "b", "b.", " (b) ", "**B**", "`B`", "B)"}) {
    EXPECT_EQ(normalize_choice(reply, kObjects), "B") << reply;
  }
}

TEST(NormalizeChoice, ExplicitAnswerMarkers) {
  EXPECT_EQ(normalize_choice("Answer: C", kObjects), "C");
  EXPECT_EQ(normalize_choice("The answer is (d).", kObjects), "D");
  EXPECT_EQ(normalize_choice("Looking at the map, A is far. Final answer: B", kObjects), "B");
  EXPECT_EQ(normalize_choice("I pick option C because it is nearest.", kObjects), "C");
  EXPECT_EQ(normalize_choice("**Answer:** **A**", kObjects), "A");
}

TEST(NormalizeChoice, LetterLabelledWithItsText) {
  EXPECT_EQ(normalize_choice("B. towel", kObjects), "B");
  EXPECT_EQ(normalize_choice("(C) chair", kObjects), "C");
}

TEST(NormalizeChoice, OptionTextAlone) {
  EXPECT_EQ(normalize_choice("towel", kObjects), "B");
  EXPECT_EQ(normalize_choice("The Pillow is the closest.", kObjects), "D");
  // The longer option wins over the one it contains.
  EXPECT_EQ(normalize_choice("It is to my back-left.", kDirections), "C");
  EXPECT_EQ(normalize_choice("left", {"A. left", "B. right"}), "A");
}

TEST(NormalizeChoice, UnletteredOptionsGetLettersInOrder) {
  EXPECT_EQ(normalize_choice("right", {"left", "right", "back"}), "B");
  EXPECT_EQ(normalize_choice("C", {"left", "right", "back"}), "C");
}

TEST(NormalizeChoice, NoSingleOptionMeansNoAnswer) {
  EXPECT_EQ(normalize_choice("", kObjects), std::nullopt);
  EXPECT_EQ(normalize_choice("I cannot tell from the images.", kObjects), std::nullopt);
  EXPECT_EQ(normalize_choice("either the chair or the towel", kObjects), std::nullopt);
  EXPECT_EQ(normalize_choice("E", kObjects), std::nullopt);  // not an option
  // An article is not a letter.
  EXPECT_EQ(normalize_choice("the answer is a table", kObjects), std::nullopt);
}

TEST(NormalizeNumber, FirstNumberWithUnitsKeptAsWritten) {
  EXPECT_EQ(normalize_number("3.5 m"), 3.5);
  EXPECT_EQ(normalize_number("about 2"), 2);
  EXPECT_EQ(normalize_number("350 cm"), 350);
  EXPECT_EQ(normalize_number("2.5m"), 2.5);
  EXPECT_EQ(normalize_number("**4**"), 4);
  EXPECT_EQ(normalize_number("-1.25"), -1.25);
}

TEST(NormalizeNumber, ThousandsSeparators) {
  EXPECT_EQ(normalize_number("1,250 cm"), 1250);
  EXPECT_EQ(normalize_number("12,345,678"), 12345678);
  EXPECT_EQ(normalize_number("3, 4 and 5"), 3);  // a list, not a separator
}

TEST(NormalizeNumber, AnswerMarkerBeatsWorking) {
  EXPECT_EQ(normalize_number("The room is 5 m by 4 m, so the answer is 20 square meters."), 20);
  EXPECT_EQ(normalize_number("Answer: 7"), 7);
}

TEST(NormalizeNumber, NumberWords) {
  EXPECT_EQ(normalize_number("There are three chairs."), 3);
  EXPECT_EQ(normalize_number("twelve"), 12);
  EXPECT_EQ(normalize_number("someone sees 2 tables"), 2);  // "one" inside a word is not a number
}

TEST(NormalizeNumber, NamesWithDigitsAreNotQuantities) {
  EXPECT_EQ(normalize_number("chair#2 is 1.5 m away"), 1.5);
  EXPECT_EQ(normalize_number("no idea"), std::nullopt);
  EXPECT_EQ(normalize_number(""), std::nullopt);
}
