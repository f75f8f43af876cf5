// `graft report [--output PREFIX] RESULTS...`: per-task bars of several
// `graft eval` runs side by side (each RESULTS a results.json or the folder
// holding one), with the paper's published GraFT numbers as a reference row
// where a run covers the same task. Writes PREFIX.png (OpenCV), PREFIX.svg and
// PREFIX.md (a Markdown table); PREFIX defaults to "report".
#pragma once

#include "cli_options.h"

namespace graft::cli {

int run_report(const Options& options);

}  // namespace graft::cli
