// What keeping connections open saves a model call: one chat call after
// another against the real mock model server on loopback, through a client
// that reuses its connections (the default) and one that opens a new TCP
// connection per call. Loopback is the best case for a new connection; over
// a network or TLS the difference grows by the round trips of the handshakes.
//   bench_model_client --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include "model/chat_client.h"
#include "mock_process.h"

namespace {

using graft::model::ChatClient;
using graft::model::ClientConfig;

mock_model::MockProcess& mock() {
  static mock_model::MockProcess process({"--model", "bench-vlm"});
  return process;
}

void BM_ChatCall(benchmark::State& state) {
  ClientConfig config;
  config.base_url = mock().base_url();
  config.model = "bench-vlm";
  config.reuse_connections = state.range(0) != 0;
  const ChatClient client(config);
  graft::model::ChatRequest request;
  request.user = {graft::model::ContentPart::text("How many chairs are in this room?")};
  request.max_tokens = 16;
  for (auto _ : state) benchmark::DoNotOptimize(client.complete(request));
  mock().reset();  // the mock records every request; keep its list short
}
BENCHMARK(BM_ChatCall)->ArgName("reuse")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
