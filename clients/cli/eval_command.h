// `graft eval`: runs a benchmark's questions through a running server's
// /v1/answer with N questions in flight, and scores them.
//
// With --output DIR it writes what lmms-eval users read: DIR/results.json
// (lmms-eval's metric keys, "<metric>,none", on its 0-1 scale under "results"
// and in percent under "results_percent") and DIR/samples_<benchmark>.jsonl,
// one line per question as it completes. A rerun with the same DIR resumes:
// questions answered before are kept, errored ones are asked again.
// 429 and 503 replies are retried after their Retry-After (else a doubling
// backoff). Exit code 1 when any question errored.
#pragma once

#include "cli_options.h"

namespace graft::cli {

int run_eval(const Options& options);

}  // namespace graft::cli
