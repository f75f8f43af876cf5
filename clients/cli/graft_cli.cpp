// graft: the command-line client of GraFT.
//   graft ask --scene ID [--option "A. left"]... "question"
//   graft eval [--benchmark vsibench|scanqa] [--concurrency N] [--output DIR] QUESTIONS...
//   graft score --benchmark vsibench|scanqa PREDICTIONS GOLD...
//   graft report [--output PREFIX] RESULTS...
// Common flags: --server URL (default $GRAFT_SERVER or http://127.0.0.1:8080),
// --backbone rules|mllm, --routing rules|model, --method NAME, --k N.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_options.h"
#include "eval_command.h"
#include "report_command.h"
#include "score_command.h"
#include "server_client.h"

namespace graft::cli {
namespace {

int ask(const Options& o) {
  if (o.scene.empty()) usage_error("ask needs --scene ID");
  if (o.positional.size() != 1) usage_error("ask needs exactly one question");
  ServerClient client(o);
  const auto [status, body, retry_after] = client.post("/v1/answer", answer_request(o, o.scene, o.positional[0], o.options));
  if (status != 200) {
    std::fprintf(stderr, "graft: %s%s\n", status ? ("HTTP " + std::to_string(status) + ": ").c_str() : "",
                 error_message(body).c_str());
    return 1;
  }
  if (o.raw_json) {
    std::cout << body.dump(2) << "\n";
    return 0;
  }
  if (body.value("needs_model", false)) {
    std::cout << "needs a model (" << body.value("family", "") << ", module " << body.value("module", "")
              << "): " << body.value("needs_model_reason", "") << "; rerun with --backbone mllm\n";
  } else {
    std::cout << body.value("answer_text", body["answer"].dump()) << "\n";
  }
  std::cerr << "family " << body.value("family", "") << ", module " << body.value("module", "")
            << ", " << body["timings_ms"].value("total", 0.0) << " ms\n";
  return 0;
}

}  // namespace
}  // namespace graft::cli

int main(int argc, char** argv) {
  using namespace graft::cli;
  const Options o = parse_args(argc, argv);
  try {
    if (o.command == "ask") return ask(o);
    if (o.command == "score") return run_score(o);
    if (o.command == "report") return run_report(o);
    return run_eval(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graft: %s\n", e.what());
    return 1;
  }
}
