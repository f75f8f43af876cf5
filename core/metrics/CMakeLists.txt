add_library(graft_metrics metrics.cpp scoring_rules.cpp ptb_tokenizer.cpp caption_metrics.cpp porter_stemmer.cpp scanqa_metrics.cpp)
target_link_libraries(graft_metrics PUBLIC graft_common)
