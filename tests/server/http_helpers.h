// Small HTTP helpers over httplib::Client for the black-box tests.
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace graft::testing {

struct Reply {
  int status = 0;  // 0: no HTTP response at all
  nlohmann::json body;
  std::string raw;
  std::string content_type;
  std::string allow;
};

inline Reply to_reply(const httplib::Result& result) {
  Reply reply;
  if (!result) return reply;
  reply.status = result->status;
  reply.raw = result->body;
  reply.content_type = result->get_header_value("Content-Type");
  reply.allow = result->get_header_value("Allow");
  reply.body = nlohmann::json::parse(result->body, nullptr, /*allow_exceptions=*/false);
  return reply;
}

inline Reply get(httplib::Client& client, const std::string& path) {
  return to_reply(client.Get(path.c_str()));
}

inline Reply post(httplib::Client& client, const std::string& path, const std::string& body) {
  return to_reply(client.Post(path.c_str(), body, "application/json"));
}

inline Reply post(httplib::Client& client, const std::string& path, const nlohmann::json& body) {
  return post(client, path, body.dump());
}

// The one error shape, with the expected code and type, and a message
// that contains `needle`.
inline void expect_error(const Reply& reply, int status, const std::string& type,
                         const std::string& needle) {
  ASSERT_EQ(reply.status, status) << reply.raw;
  EXPECT_EQ(reply.content_type, "application/json");
  ASSERT_TRUE(reply.body.is_object()) << "error body is not JSON: " << reply.raw;
  ASSERT_TRUE(reply.body.contains("error")) << reply.raw;
  const auto& error = reply.body["error"];
  EXPECT_EQ(error.value("code", 0), status) << reply.raw;
  EXPECT_EQ(error.value("type", ""), type) << reply.raw;
  EXPECT_NE(error.value("message", "").find(needle), std::string::npos)
      << "message should mention '" << needle << "': " << reply.raw;
}

// Polls GET /ready until 200; false when it never gets there.
inline bool wait_until_ready(httplib::Client& client, double timeout_s = 60) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto res = client.Get("/ready"); res && res->status == 200) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Sends `bytes` on a fresh connection and reads until the server closes it
// (or `timeout_s` passes); what came back.
inline std::string raw_exchange(int port, const std::string& bytes, int timeout_s) {
  const int sock = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (connect(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      send(sock, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size())) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
    char buffer[4096];
    while (std::chrono::steady_clock::now() < give_up) {
      pollfd p{sock, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      const ssize_t n = recv(sock, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      reply.append(buffer, static_cast<size_t>(n));
    }
  }
  close(sock);
  return reply;
}

}  // namespace graft::testing
