#pragma once
// The HTTP API (SPEC §7; docs/http-api.md) as a function from request to response, apart from the
// socket: routing, the bearer token, validation and the JSON answers. Every failure becomes a JSON
// error {"error", "field"} with its status — 400 bad input, 401 no token, 404 unknown path or id,
// 405 wrong method, 422 work above the cost budget, 500/503 internal or store failure — and never an
// exception.
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "run_cost.hpp"
#include "run_store.hpp"
#include "work_scheduler.hpp"

namespace hvi::server {

struct ApiRequest {
  std::string method;  // "GET", "HEAD", "POST", ...
  std::string path;  // percent-decoded, without the query
  std::multimap<std::string, std::string> query;
  std::string body;
  std::string authorization;  // the Authorization header, "" when absent
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

struct ApiOptions {
  std::string token;  // when set, POST and DELETE need "Authorization: Bearer <token>"
  CostBudget budget;  // runs and campaigns estimated above it are refused (422)
};

class HttpApi {
 public:
  // The store is the API's own connection; the scheduler queues and cancels the work.
  HttpApi(RunStore& store, WorkScheduler& scheduler, ApiOptions options);

  ApiResponse handle(const ApiRequest& request) noexcept;

 private:
  ApiResponse route(const ApiRequest& request);
  void require_token(const ApiRequest& request) const;

  ApiResponse index_page(const ApiRequest& request);
  ApiResponse health();
  ApiResponse list_campaigns();
  ApiResponse submit_campaign(const ApiRequest& request);
  ApiResponse get_campaign(const std::string& id);
  ApiResponse cancel_campaign(const std::string& id);
  ApiResponse get_ble(const std::string& id, bool as_svg);
  ApiResponse submit_run(const ApiRequest& request);
  ApiResponse get_run(const std::string& id);
  ApiResponse cancel_run(const std::string& id);

  std::int64_t existing_campaign(const std::string& id);  // 404 unless stored
  std::int64_t existing_run_request(const std::string& id);

  RunStore& store_;
  WorkScheduler& scheduler_;
  ApiOptions options_;
  // Finding-or-creating a campaign is a read then a write: one submission at a time, so two equal
  // documents posted together are one campaign.
  std::mutex submit_mutex_;
};

// A JSON error body: {"error": message, "field": field or null}.
ApiResponse error_response(int status, const std::string& field, const std::string& message);

}  // namespace hvi::server
