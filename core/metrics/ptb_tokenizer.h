// Penn-Treebank-style tokenisation as the COCO caption toolkit applies it
// before BLEU, METEOR, ROUGE-L and CIDEr: the Stanford PTBTokenizer run with
// -lowerCase, then the toolkit's punctuation tokens dropped.
//
// The rules, applied in one left-to-right pass over the bytes (no regular
// expressions, linear in the input):
//  1. ASCII letters are lower-cased; other bytes (UTF-8 included) are kept.
//  2. Whitespace separates tokens and never appears in one.
//  3. A word is a run of letters, digits and non-ASCII bytes. It continues
//     through '-' and '/' between two word characters (t-shirt, and/or),
//     through '.' and ',' between two digits (2.5, 1,000), and through '.'
//     between two letters (u.s), as the PTB keeps compounds, numbers and
//     abbreviations whole.
//  4. Clitics split the Treebank way: a word followed by 's 'm 'd 're 've 'll
//     keeps the apostrophe on the clitic (it's -> it 's, we'll -> we 'll);
//     n't splits before the n (don't -> do n't, can't -> ca n't,
//     won't -> wo n't); cannot -> can not.
//  5. Every other ASCII punctuation or symbol byte is a token of its own, except
//     that runs of '.' ("...") and of '-' ("--") are one token.
//  6. The toolkit then drops the tokens  '' ' `` ` -LRB- -RRB- -LCB- -RCB- . ? !
//     , : - -- ... ;  -- here: quotes of every kind, brackets of every kind,
//     and . ? ! , : ; - -- ... runs. Symbols such as $ % & # @ * + = / < > stay.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace graft::metrics {

std::vector<std::string> ptb_tokenize(std::string_view text);

// The tokens joined by single spaces, the form the toolkit's scorers read.
std::string ptb_tokenized(std::string_view text);

}  // namespace graft::metrics
