#include <gtest/gtest.h>

#include "scene/scene.h"

using graft::scene::ClassVocabulary;

TEST(ClassVocabulary, FoldsCaseSeparatorsAndPlurals) {
  EXPECT_EQ(ClassVocabulary::fold_spelling("Trash_Bins"), "trash bin");
  EXPECT_EQ(ClassVocabulary::fold_spelling("  kitchen-Cabinets "), "kitchen cabinet");
  EXPECT_EQ(ClassVocabulary::fold_spelling("shelves"), "shelf");
  EXPECT_EQ(ClassVocabulary::fold_spelling("boxes"), "box");
  EXPECT_EQ(ClassVocabulary::fold_spelling("couches"), "couch");
  EXPECT_EQ(ClassVocabulary::fold_spelling("pillows"), "pillow");
  EXPECT_EQ(ClassVocabulary::fold_spelling("libraries"), "library");
}

TEST(ClassVocabulary, KeepsSingularWordsEndingInS) {
  EXPECT_EQ(ClassVocabulary::fold_spelling("glass"), "glass");
  EXPECT_EQ(ClassVocabulary::fold_spelling("mattress"), "mattress");
  EXPECT_EQ(ClassVocabulary::fold_spelling("cactus"), "cactus");
  EXPECT_EQ(ClassVocabulary::fold_spelling("bus"), "bus");
}

TEST(ClassVocabulary, AppliesSynonymsAfterFolding) {
  const ClassVocabulary vocab = ClassVocabulary::with_default_synonyms();
  EXPECT_EQ(vocab.fold("Television"), "tv");
  EXPECT_EQ(vocab.fold("trash cans"), "trash bin");
  EXPECT_EQ(vocab.fold("fridges"), "refrigerator");
  EXPECT_EQ(vocab.fold("chair"), "chair");
  const ClassVocabulary custom(std::map<std::string, std::string>{{"Cupboards", "cabinet"}});
  EXPECT_EQ(custom.fold("cupboard"), "cabinet");
}
