// The `graft` CLI's connection to a running GraFT server.
#pragma once

#include <httplib.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "cli_options.h"

namespace graft::cli {

struct Reply {
  int status = 0;  // 0: the server could not be reached
  nlohmann::json body;
  double retry_after_s = -1;  // the Retry-After header in seconds, -1 when absent
};

class ServerClient {
 public:
  explicit ServerClient(const Options& options);
  Reply post(const std::string& path, const nlohmann::json& body);
  Reply get(const std::string& path);

 private:
  httplib::Client client_;
};

// The /v1/answer body for one question.
nlohmann::json answer_request(const Options& o, const std::string& scene, const std::string& question,
                              const nlohmann::json& options);

// The message of an error body, or the body itself.
std::string error_message(const nlohmann::json& body);

}  // namespace graft::cli
