// `graft score --benchmark scanqa|vsibench PREDICTIONS GOLD...`: scores a
// predictions file offline (no server), prints a table and writes JSON.
#pragma once

#include "cli_options.h"

namespace graft::cli {

int run_score(const Options& options);

}  // namespace graft::cli
