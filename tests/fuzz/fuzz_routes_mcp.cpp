// POST /mcp in process: any JSON-RPC message or batch, and through tools/call
// every REST operation it dispatches to; input layout in route_fuzzing.h.
#include "route_fuzzing.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::vector<graft::fuzz::RouteTemplate> routes = {{"POST", "/mcp"}};
  return graft::fuzz::fuzz_routes(routes, data, size);
}
