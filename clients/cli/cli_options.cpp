#include "cli_options.h"

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "common/error.h"

namespace graft::cli {
namespace {

const char* kUsage =
    "usage: graft ask --scene ID [--option TEXT]... [flags] \"question\"\n"
    "       graft eval [--benchmark vsibench|scanqa] [--scoring RULE] [--concurrency N] [--output DIR]\n"
    "                  [--output-format graft|lmms-eval] [--model NAME] [--report FILE] [--limit N] [flags]\n"
    "                  QUESTIONS.json|.jsonl...\n"
    "       graft score --benchmark vsibench|scanqa [--scoring RULE] [--output FILE]\n"
    "                   [--output-format graft|lmms-eval --output DIR] PREDICTIONS [GOLD...]\n"
    "       graft report [--output PREFIX] [--mixed-scoring] RESULTS.json|DIR...\n"
    "rules: vsibench (default), vsibench-lmms-current; scanqa (default)\n"
    "flags: --server URL  --backbone rules|mllm  --routing rules|model\n"
    "       --method graft|serialized_graph|video|tools|bev|ego  --k N  --timeout S\n";

int to_int(const std::string& flag, const std::string& value, int min) {
  try {
    size_t used = 0;
    const int n = std::stoi(value, &used);
    if (used == value.size() && n >= min) return n;
  } catch (const std::exception&) {
  }
  usage_error(flag + (min == 0 ? " needs a non-negative integer" : " needs a positive integer") + ", got '" + value +
              "'");
}

}  // namespace

void usage_error(const std::string& message) {
  std::fprintf(stderr, "graft: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

Options parse_args(int argc, char** argv) {
  if (argc < 2) usage_error("no command");
  Options o;
  o.command = argv[1];
  if (o.command == "-h" || o.command == "--help") {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  if (o.command != "ask" && o.command != "eval" && o.command != "score" && o.command != "report") {
    usage_error("unknown command '" + o.command + "'");
  }
  o.server = std::getenv("GRAFT_SERVER") ? std::getenv("GRAFT_SERVER") : "http://127.0.0.1:8080";
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--server") o.server = value();
    else if (arg == "--scene") o.scene = value();
    else if (arg == "--option") o.options.push_back(value());
    else if (arg == "--backbone") o.backbone = value();
    else if (arg == "--routing") o.routing = value();
    else if (arg == "--method") o.method = value();
    else if (arg == "--report") o.report = value();
    else if (arg == "--output") o.output = value();
    else if (arg == "--benchmark") o.benchmark = value();
    else if (arg == "--scoring") o.scoring = value();
    else if (arg == "--output-format") o.output_format = value();
    else if (arg == "--model") o.model = value();
    else if (arg == "--k") o.k = to_int(arg, value(), 0);
    else if (arg == "--limit") o.limit = to_int(arg, value(), 0);
    else if (arg == "--timeout") o.timeout_s = to_int(arg, value(), 0);
    else if (arg == "--concurrency") o.concurrency = to_int(arg, value(), 1);
    else if (arg == "--json") o.raw_json = true;
    else if (arg == "--mixed-scoring") o.mixed_scoring = true;
    else if (arg.rfind("--", 0) == 0) usage_error("unknown flag " + arg);
    else o.positional.push_back(arg);
  }
  if (!o.benchmark.empty() && o.benchmark != "vsibench" && o.benchmark != "scanqa") {
    usage_error("--benchmark must be vsibench or scanqa, got '" + o.benchmark + "'");
  }
  if (o.output_format != "graft" && o.output_format != "lmms-eval") {
    usage_error("--output-format must be graft or lmms-eval, got '" + o.output_format + "'");
  }
  if (o.concurrency > 256) usage_error("--concurrency is at most 256");
  return o;
}

const metrics::ScoringRule& scoring_rule_of(const Options& o) {
  const std::string benchmark = o.benchmark.empty() ? "vsibench" : o.benchmark;
  try {
    return metrics::scoring_rule(o.scoring.empty() ? benchmark : o.scoring, benchmark);
  } catch (const Error& e) {
    usage_error(std::string("--scoring: ") + e.what());
  }
}

}  // namespace graft::cli
