// GET /metrics: the Prometheus text exposition (metrics.h). It needs the API
// key like every route but /health and /ready when keys are configured;
// Prometheus sends one with `authorization: {credentials_file: ...}`.
#include "routes.h"

namespace graft::server {

OperationHandler handlers::metrics(const ServerContext& context) {
  context.metrics.watch_scenes(&context.registry);
  return [&context](const OperationCall&) {
    return OperationReply::content(context.metrics.render(), "text/plain; version=0.0.4; charset=utf-8");
  };
}

}  // namespace graft::server
