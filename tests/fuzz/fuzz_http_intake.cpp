// The raw HTTP path as the event loop drives it: bytes arrive through a real
// socket in pieces (byte 0 sets the piece size), PendingRequest assembles
// each request as they come, and a complete one is read to its end as a
// worker reads it. Checked: the requests found (method, target, body, or the
// refusal's status) are the same whatever the piece size, as if all bytes
// came at once; a request called complete never needs a byte more (its body
// is read in buffered-only mode, a 500 otherwise); every refusal is a graft::Error with a 4xx
// of the intake (400, 413, 415, 431); nothing else is thrown.
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "error_mapping.h"
#include "fuzz_support.h"
#include "http/http_intake.h"

using graft::fuzz::fail;
using graft::server::ConnectionInput;
using graft::server::IntakeLimits;
using graft::server::PendingRequest;

namespace {

IntakeLimits limits() {
  IntakeLimits l;
  l.body_limit_bytes = 4096;
  l.max_header_count = 16;
  l.max_header_bytes = 1024;
  l.read_timeout_s = 5;
  l.header_timeout_s = 5;
  return l;
}

// What one request came to.
std::string outcome(PendingRequest& request) {
  if (const auto& refusal = request.refusal()) {
    try {
      std::rethrow_exception(refusal);
    } catch (const graft::Error& e) {
      const int status = graft::server::http_status(e.kind());
      if (status != 400 && status != 413 && status != 415 && status != 431)
        fail("a refusal with status " + std::to_string(status) + ": " + e.what());
      return "refused " + std::to_string(status);
    } catch (...) {
      fail("a refusal that is not a graft::Error");
    }
  }
  const auto& req = request.head().request;
  return "request " + req.method + " " + req.target + " [" + req.body + "]";
}

// Feeds `bytes` in pieces of `piece` through a socket pair; the requests'
// outcomes in order, "incomplete" for one the bytes end inside of.
std::vector<std::string> assemble(std::string_view bytes, std::size_t piece) {
  int ends[2];
  if (socketpair(AF_UNIX, SOCK_STREAM, 0, ends) != 0) fail("socketpair failed");
  const IntakeLimits l = limits();
  ConnectionInput in(ends[1]);
  PendingRequest request;
  std::vector<std::string> found;
  std::size_t sent = 0;
  bool refused = false;
  while (!refused) {
    const auto progress = request.advance(in, l, {});  // no body rules: the limits, JSON only
    request.continue_due();
    if (progress == PendingRequest::Progress::Complete) {
      // Buffered-only: a request called complete never needs a byte more
      // (read_rest refuses with a 500 if it does).
      request.read_rest(in, l);
      refused = static_cast<bool>(request.refusal());
      found.push_back(outcome(request));
      request = PendingRequest();
      continue;
    }
    if (sent == bytes.size()) {
      if (!in.pending().empty()) found.push_back("incomplete");
      break;
    }
    const std::size_t n = std::min(piece, bytes.size() - sent);
    if (send(ends[0], bytes.data() + sent, n, 0) != static_cast<ssize_t>(n)) fail("send failed");
    sent += n;
    while (in.receive_now() == ConnectionInput::Receive::Data) {
    }
  }
  close(ends[0]);
  close(ends[1]);
  return found;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > 16384) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::size_t piece = 1 + data[0] % 64;
  const auto whole = assemble(bytes, bytes.size() + 1);
  const auto pieces = assemble(bytes, piece);
  if (whole != pieces) {
    std::string both = "all at once:";
    for (const auto& o : whole) both += "\n  " + o;
    both += "\nin pieces of " + std::to_string(piece) + ":";
    for (const auto& o : pieces) both += "\n  " + o;
    fail("the requests depend on how the bytes arrived\n" + both);
  }
  return 0;
}
