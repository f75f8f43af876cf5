// In-process fuzzing of the server's request path: the real Router with every
// route registered over the bundled sample scene, the rules backbone only (no
// model configured, so nothing leaves the process).
//
// A fuzz input is: byte 0 picks a route of the family's table
// ((byte - 'a') mod size, so seed files can be text), byte 1 sets flags
// (bit 0: Accept: image/png; bit 1: the other method, for 405s), then
// - when the route's path has a "{}" slot: its text, up to the first '\n';
// - for GET: a query string "name=value&..."; for POST: the body.
// Checked: the router answers every input; no 500 (an exception the mapper did
// not know); every error body has the one shape with code = status (for /mcp,
// JSON-RPC's error object may stand in its place); JSON
// bodies parse; a PNG body is a PNG.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace graft::fuzz {

struct RouteTemplate {
  std::string method;  // GET | POST
  std::string path;    // may hold one "{}" filled from the input
};

int fuzz_routes(const std::vector<RouteTemplate>& routes, const uint8_t* data, size_t size);

}  // namespace graft::fuzz
