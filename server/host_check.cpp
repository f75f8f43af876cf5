#include "host_check.h"

#include <cctype>

namespace graft::server {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Equal ignoring ASCII case; `lower_case` is already lower case (an entry).
bool same_letters(std::string_view s, std::string_view lower_case) {
  if (s.size() != lower_case.size()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[i])) != lower_case[i]) return false;
  }
  return true;
}

bool ends_with(std::string_view s, std::string_view lower_case_suffix) {
  return s.size() >= lower_case_suffix.size() &&
         same_letters(s.substr(s.size() - lower_case_suffix.size()), lower_case_suffix);
}

}  // namespace

bool is_loopback_address(std::string_view host) {
  if (host == "localhost" || host == "::1" || host == "[::1]") return true;
  if (host.rfind("127.", 0) != 0) return false;
  int dots = 0;
  for (char c : host) {
    if (c == '.') ++dots;
    else if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return dots == 3;
}

namespace {

bool is_hex(char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; }

// RFC 3986 reg-name or IPv4address: unreserved, sub-delims and %XX.
bool is_reg_name(std::string_view name) {
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '%') {
      if (i + 2 >= name.size() || !is_hex(name[i + 1]) || !is_hex(name[i + 2])) return false;
      i += 2;
    } else if (!std::isalnum(static_cast<unsigned char>(c)) &&
               std::string_view("-._~!$&'()*+,;=").find(c) == std::string_view::npos) {
      return false;
    }
  }
  return true;
}

// An IP-literal's inside: an IPv6 address (hex, ':' and a dotted tail).
bool is_ipv6_text(std::string_view text) {
  if (text.find(':') == std::string_view::npos) return false;
  for (char c : text)
    if (!is_hex(c) && c != ':' && c != '.') return false;
  return true;
}

// Empty or 1-5 digits up to 65535.
bool is_port(std::string_view port) {
  if (port.size() > 5) return false;
  unsigned value = 0;
  for (char c : port) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    value = value * 10 + static_cast<unsigned>(c - '0');
  }
  return value <= 65535;
}

}  // namespace

std::string_view host_without_port(std::string_view host_header) {
  std::string_view host = host_header, rest;
  if (!host_header.empty() && host_header.front() == '[') {
    const std::size_t close = host_header.find(']');
    if (close == std::string_view::npos || !is_ipv6_text(host_header.substr(1, close - 1))) return {};
    host = host_header.substr(0, close + 1);
    rest = host_header.substr(close + 1);
  } else {
    const std::size_t colon = host_header.find(':');
    host = host_header.substr(0, colon);
    if (colon != std::string_view::npos) rest = host_header.substr(colon);
    if (!is_reg_name(host)) return {};
  }
  if (!rest.empty() && (rest.front() != ':' || !is_port(rest.substr(1)))) return {};
  return host;
}

bool is_host_entry(const std::string& entry) {
  if (entry == "*") return true;
  return !entry.empty() && entry.find_first_of(" \t/") == std::string::npos && host_without_port(entry) == entry;
}

HostAllowList::HostAllowList(const std::vector<std::string>& entries, bool loopback_bind) {
  for (const std::string& entry : entries) {
    if (entry == "*") {
      any_ = true;
      continue;
    }
    names_.push_back(lower(entry));
  }
  if (entries.empty()) {
    if (loopback_bind) names_ = {"localhost", "127.0.0.1", "[::1]"};
    else any_ = true;
  }
}

bool HostAllowList::allows(std::string_view host_header) const {
  if (any_) return true;
  const std::string_view host = host_without_port(host_header);
  if (host.empty()) return false;
  for (const std::string& name : names_) {
    if (name.front() == '.' ? (same_letters(host, std::string_view(name).substr(1)) || ends_with(host, name))
                            : same_letters(host, name))
      return true;
  }
  return false;
}

std::string HostAllowList::describe() const {
  if (any_) return "*";
  std::string out;
  for (const std::string& name : names_) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace graft::server
