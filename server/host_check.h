// The Host allow-list (server.allowed_hosts), against DNS rebinding: a web page
// whose own name an attacker re-points at this server's address sends its
// requests with that name as Host, which no allow-list holds.
//
// Entries are host names or addresses, matched case-insensitively against the
// Host header without its port; an entry starting with "." matches that name
// and every name under it; "*" allows any Host. An empty list allows any Host,
// except on a loopback bind, where it means the loopback names (localhost,
// 127.0.0.1, [::1]): a server only this machine can reach is the one a
// rebinding page can reach too.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace graft::server {

// 127.0.0.0/8, ::1 (bare or in brackets) and "localhost".
bool is_loopback_address(std::string_view host);

// The host part of a Host header value: "[::1]:8080" -> "[::1]", "a.b:80" -> "a.b";
// empty unless the value is an RFC 3986 host with an optional numeric port
// ("[::1]evil", "localhost:abc" and "a b" are no host at all).
std::string_view host_without_port(std::string_view host_header);

// "*", or a name or address without port, path or space (IPv6 in brackets):
// what the config reader accepts in server.allowed_hosts.
bool is_host_entry(const std::string& entry);

class HostAllowList {
 public:
  // `entries`: each is_host_entry.
  HostAllowList(const std::vector<std::string>& entries, bool loopback_bind);

  bool allows_any() const { return any_; }
  // An absent Host header (HTTP/1.0) is allowed only when any Host is.
  bool allows(std::string_view host_header) const;
  // What the refusal message names: the entries in force.
  std::string describe() const;

 private:
  bool any_ = false;
  std::vector<std::string> names_;  // lower case; ".x" = x and its subdomains
};

}  // namespace graft::server
