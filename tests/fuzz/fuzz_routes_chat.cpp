// POST /v1/chat/completions and GET /v1/models in process, with the rules
// backbone (no model is configured, so graft.backbone "mllm" is refused);
// input layout in route_fuzzing.h. A streamed reply (text/event-stream) is
// checked as any non-JSON success: it must not be an error.
#include "route_fuzzing.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::vector<graft::fuzz::RouteTemplate> routes = {
      {"POST", "/v1/chat/completions"},
      {"GET", "/v1/models"},
      {"GET", "/v1/models/graft/{}"},
  };
  return graft::fuzz::fuzz_routes(routes, data, size);
}
