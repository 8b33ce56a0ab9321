// Issue 14's defences of `hvi serve`, met as an attacker or a careless client would meet them:
// clients that stall (a slowloris, idle sockets past the connection limit, bodies that never come),
// every refused request class with its status, the queue's limits, keep-alive after a refusal, and
// answers that name no folder of the server. Then the pieces behind them, directly: the framing
// rules, the origin policy, the text limits and the path redaction.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "api_error.hpp"
#include "config_error.hpp"
#include "data_dirs.hpp"
#include "message_framing.hpp"
#include "origin_policy.hpp"
#include "path_redaction.hpp"
#include "serve_client.hpp"
#include "text_limits.hpp"

namespace {

using namespace hvi::serve_test;
using hvi::server::ApiError;

// The JSON body of a raw answer.
json body_of(const std::string& answer) {
  const std::size_t start = answer.find("\r\n\r\n");
  return start == std::string::npos ? json() : json::parse(answer.substr(start + 4), nullptr, false);
}

std::string field_of(const std::string& answer) {
  const json body = body_of(answer);
  return body.is_object() && body.contains("field") && body["field"].is_string() ? body["field"].get<std::string>()
                                                                                 : "";
}

// A POST as raw bytes, from any loopback source address (a second submitter).
std::string raw_post(int port, const std::string& path, const std::string& body, const std::string& from,
                     const std::string& extra_headers = "") {
  return raw_exchange(port,
                      "POST " + path + " HTTP/1.1\r\n" + host_header(port) +
                          "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n" +
                          extra_headers + "\r\n" + body,
                      true, from);
}

// GET /api/health on a fresh connection: its status and how long the answer took.
std::pair<int, double> timed_health(int port) {
  const auto start = Clock::now();
  const Reply r = get(port, "/api/health");
  return {r.status, seconds_since(start)};
}

// ---------------------------------------------------------------------------------------------
// Clients that stall.

TEST(HttpHardening, HealthAnswersWithinASecondWhileSixtyFourClientsStall) {
  ScratchDir dir("slowloris");
  ServeProcess server(dir.file("hvi.db"), dir.path() / "serve.log");  // 16 HTTP threads
  const int port = server.port();

  // 32 clients send a request head at one byte a second, 32 connect and send nothing: four times
  // as many as the server has threads.
  constexpr int trickling = 32, idle = 32;
  std::vector<std::unique_ptr<RawConnection>> clients;
  for (int i = 0; i < trickling + idle; ++i) {
    clients.push_back(std::make_unique<RawConnection>(port));
    ASSERT_TRUE(clients.back()->connected()) << i;
  }
  const auto connected_at = Clock::now();
  const std::string head = "GET /api/health HTTP/1.1\r\n" + host_header(port);
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    for (std::size_t byte = 0; !stop && byte < head.size(); ++byte) {
      for (int i = 0; i < trickling; ++i) clients[i]->send(head.substr(byte, 1));
      for (int tick = 0; tick < 10 && !stop; ++tick) std::this_thread::sleep_for(100ms);
    }
  });

  std::this_thread::sleep_for(300ms);
  double slowest = 0;
  for (int i = 0; i < 5; ++i) {
    const auto [status, seconds] = timed_health(port);
    EXPECT_EQ(status, 200) << "health, try " << i;
    EXPECT_LT(seconds, 1.0) << "health, try " << i;
    slowest = std::max(slowest, seconds);
    std::this_thread::sleep_for(400ms);
  }
  std::printf("health with %d stalled clients (16 threads): slowest of 5 answers %.4f s\n", trickling + idle, slowest);

  // None of them ever completes a head: each is answered 408 and closed when its 5 s are up.
  int closed_408 = 0;
  for (auto& client : clients) {
    std::string received;
    if (client->closed_by_server(std::max(0.1, 7.0 - seconds_since(connected_at)), &received) &&
        raw_status(received) == 408)
      ++closed_408;
  }
  stop = true;
  trickle.join();
  std::printf("stalled clients closed with 408: %d of %d, %.1f s after connecting\n", closed_408, trickling + idle,
              seconds_since(connected_at));
  EXPECT_EQ(closed_408, trickling + idle);
  EXPECT_EQ(get(port, "/api/health").status, 200);
}

TEST(HttpHardening, OverTheConnectionLimitTheLongestWaitingClientIsDropped) {
  ScratchDir dir("connection_limit");
  ServeProcess server(dir.file("hvi.db"), dir.path() / "serve.log", {"--max-connections", "32"});
  const int port = server.port();

  // Twice the limit of idle sockets: each newcomer is let in and the longest-waiting one dropped.
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 64; ++i) idle.push_back(std::make_unique<RawConnection>(port));
  for (int i = 0; i < 3; ++i) {
    const auto [status, seconds] = timed_health(port);
    EXPECT_EQ(status, 200);
    EXPECT_LT(seconds, 1.0);
  }
  std::string dropped;
  EXPECT_TRUE(idle.front()->closed_by_server(1.0, &dropped)) << "the oldest idle socket is still open";
  EXPECT_EQ(raw_status(dropped), 503) << dropped;
  EXPECT_NE(body_of(dropped).value("error", "").find("make room"), std::string::npos) << dropped;
  EXPECT_FALSE(idle.back()->closed_by_server(0.2)) << "the newest idle socket was dropped before older ones";
}

TEST(HttpHardening, SlowBodiesLeaveThreadsForEveryoneElse) {
  ScratchDir dir("slow_bodies");
  ServeProcess server(dir.file("hvi.db"), dir.path() / "serve.log");
  const int port = server.port();

  // More uploads than threads, each a complete head and then one byte of its 1000-byte body.
  std::vector<std::unique_ptr<RawConnection>> uploads;
  for (int i = 0; i < 24; ++i) {
    uploads.push_back(std::make_unique<RawConnection>(port));
    uploads.back()->send("POST /api/runs HTTP/1.1\r\n" + host_header(port) +
                         "Content-Type: application/json\r\nContent-Length: 1000\r\n\r\n{");
  }
  const auto sent_at = Clock::now();
  std::this_thread::sleep_for(300ms);
  for (int i = 0; i < 3; ++i) {
    const auto [status, seconds] = timed_health(port);
    EXPECT_EQ(status, 200);
    EXPECT_LT(seconds, 1.0) << "the uploads hold the threads that answer GETs";
  }
  // A body that stops coming is answered 408 (field body) once 5 s pass without a byte.
  const std::string answer = uploads.front()->answer(12.0);
  std::printf("a stalled upload was answered %d after %.1f s\n", raw_status(answer), seconds_since(sent_at));
  EXPECT_EQ(raw_status(answer), 408) << answer;
  EXPECT_EQ(field_of(answer), "body");
}

// ---------------------------------------------------------------------------------------------
// Requests refused on sight.

TEST(HttpHardening, EachRefusedRequestClassGetsItsStatus) {
  ScratchDir dir("refused");
  const std::string token = "t0ken";
  ServeProcess server(dir.file("hvi.db"), dir.path() / "serve.log", {"--token", token});
  const int port = server.port();
  const std::string host = host_header(port), auth = "Authorization: Bearer " + token + "\r\n";
  const std::string scene = small_run(2.0).dump();
  const auto post_with = [&](const std::string& headers, const std::string& body, const std::string& path) {
    return "POST " + path + " HTTP/1.1\r\n" + headers + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" +
           body;
  };
  const std::string json_type = "Content-Type: application/json\r\n";
  json long_scene = small_run(2.0);
  long_scene["description"] = std::string(5000, 'x');
  json long_campaign = tiny_campaign("long");
  long_campaign["shield"]["description"] = std::string(5000, 'x');

  struct Case {
    std::string what, request;
    int status;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"text/plain body (cross-site form)", post_with(host + auth + "Content-Type: text/plain\r\n", scene, "/api/runs"),
       415, "Content-Type"},
      {"form-encoded body",
       post_with(host + auth + "Content-Type: application/x-www-form-urlencoded\r\n", scene, "/api/runs"), 415,
       "Content-Type"},
      {"multipart body",
       post_with(host + auth + "Content-Type: multipart/form-data; boundary=x\r\n", scene, "/api/runs"), 415,
       "Content-Type"},
      {"body without Content-Type", post_with(host + auth, scene, "/api/runs"), 415, "Content-Type"},
      {"foreign Host (DNS rebinding), a read",
       "GET /api/health HTTP/1.1\r\nHost: evil.example:" + std::to_string(port) + "\r\n\r\n", 403, "Host"},
      {"foreign Host and Origin, text/plain (the issue's case)",
       post_with("Host: evil.example:8080\r\nOrigin: http://evil.example\r\n" + auth + "Content-Type: text/plain\r\n",
                 scene, "/api/runs"),
       403, "Host"},
      {"foreign Origin on a JSON POST",
       post_with(host + "Origin: http://evil.example\r\n" + auth + json_type, scene, "/api/runs"), 403, "Origin"},
      {"Origin: null (a sandboxed page)", post_with(host + "Origin: null\r\n" + auth + json_type, scene, "/api/runs"),
       403, "Origin"},
      {"no Host", "GET /api/health HTTP/1.1\r\n\r\n", 400, "Host"},
      {"two Host headers", "GET /api/health HTTP/1.1\r\n" + host + host + "\r\n", 400, "Host"},
      {"declared body over 1 MiB",
       "POST /api/runs HTTP/1.1\r\n" + host + auth + json_type + "Content-Length: 5000000\r\n\r\n", 413,
       "Content-Length"},
      {"negative Content-Length",
       "POST /api/runs HTTP/1.1\r\n" + host + auth + json_type + "Content-Length: -1\r\n\r\n", 413, "Content-Length"},
      {"Expect: 100-continue with 5 MB",
       "POST /api/runs HTTP/1.1\r\n" + host + auth + json_type +
           "Content-Length: 5000000\r\nExpect: 100-continue\r\n\r\n",
       413, "Content-Length"},
      {"two different Content-Length",
       "POST /api/runs HTTP/1.1\r\n" + host + auth + json_type + "Content-Length: 2\r\nContent-Length: 3\r\n\r\n{}",
       400, "Content-Length"},
      {"Content-Length with chunked",
       "POST /api/runs HTTP/1.1\r\n" + host + auth + json_type +
           "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n",
       400, "Transfer-Encoding"},
      {"Transfer-Encoding: gzip",
       "POST /api/runs HTTP/1.1\r\n" + host + auth + json_type + "Transfer-Encoding: gzip\r\n\r\n", 501,
       "Transfer-Encoding"},
      {"Expect: other", "GET /api/health HTTP/1.1\r\n" + host + "Expect: fast-answer\r\n\r\n", 417, "Expect"},
      {"no token, unknown path (401 before 404)", post_with(host + json_type, "{}", "/api/nothing"), 401,
       "Authorization"},
      {"no token, wrong method (401 before 405)", post_with(host + json_type, "{}", "/api/campaigns/1/ble"), 401,
       "Authorization"},
      {"no token, PUT", "PUT /api/campaigns HTTP/1.1\r\n" + host + json_type + "Content-Length: 2\r\n\r\n{}", 401,
       "Authorization"},
      {"token, unknown path", post_with(host + auth + json_type, "{}", "/api/nothing"), 404, "path"},
      {"token, wrong method", post_with(host + auth + json_type, "{}", "/api/campaigns/1/ble"), 405, "method"},
      {"scene description over 4 KiB", post_with(host + auth + json_type, long_scene.dump(), "/api/runs"), 400,
       "description"},
      {"campaign shield description over 4 KiB",
       post_with(host + auth + json_type, long_campaign.dump(), "/api/campaigns"), 400, "shield.description"},
      {"key over 128 bytes", post_with(host + auth + json_type, "{\"" + std::string(200, 'k') + "\": 1}", "/api/runs"),
       400, "body"},
      {"request head over 16 KiB",
       "GET /api/health HTTP/1.1\r\n" + host + "X-Padding: " + std::string(20000, 'p') + "\r\n\r\n", 431, "request"},
      {"request line over 16 KiB", "GET /" + std::string(20000, 'a') + " HTTP/1.1\r\n" + host + "\r\n", 414, "request"},
  };
  std::printf("%-56s %s\n", "request class", "status (field)");
  for (const Case& c : cases) {
    const auto start = Clock::now();
    const std::string answer = raw_exchange(port, c.request);
    const double seconds = seconds_since(start);
    std::printf("%-56s %d (%s) in %.3f s\n", c.what.c_str(), raw_status(answer), field_of(answer).c_str(), seconds);
    EXPECT_EQ(raw_status(answer), c.status) << c.what << ": " << answer;
    EXPECT_EQ(field_of(answer), c.field) << c.what << ": " << answer;
    EXPECT_LT(seconds, 1.0) << c.what << ": answered only after a read timeout";
    EXPECT_EQ(answer.find("100 Continue"), std::string::npos) << c.what;
  }

  // Nothing refused was stored; the same scene sent properly is accepted.
  const json health = get(port, "/api/health").doc();
  EXPECT_EQ(
      health["queue"]["queued"].get<int>() + health["queue"]["running"].get<int>() + health["queue"]["done"].get<int>(),
      0)
      << health.dump();
  EXPECT_EQ(raw_status(raw_exchange(port, post_with(host + auth + json_type, scene, "/api/runs"))), 202);
  // 100-continue within the limit is answered "100 Continue", then the request itself.
  RawConnection expecting(port);
  expecting.send("POST /api/runs HTTP/1.1\r\n" + host + auth + json_type +
                 "Content-Length: " + std::to_string(scene.size()) + "\r\nExpect: 100-continue\r\n\r\n");
  EXPECT_EQ(raw_status(expecting.answer()), 100);
  expecting.send(scene);
  EXPECT_EQ(raw_status(expecting.answer()), 202);
}

TEST(HttpHardening, QueueLimitsPerServerAndPerSubmitter) {
  ScratchDir dir("queue_limits");
  // One worker: the first campaign holds it, the rest wait in the queue.
  ServeProcess server(dir.file("hvi.db"), dir.path() / "serve.log",
                      {"--workers", "1", "--max-queue", "3", "--max-queue-per-submitter", "2"});
  const int port = server.port();
  const std::string first = "127.0.0.1", second = "127.0.0.2";
  const auto submit = [&](const json& campaign, const std::string& from) {
    return raw_post(port, "/api/campaigns", campaign.dump(), from);
  };
  const auto id_of = [](const std::string& answer) { return body_of(answer).value("id", 0LL); };

  const std::string holding = submit(slow_campaign("holding"), first);
  ASSERT_EQ(raw_status(holding), 202) << holding;
  const std::string waiting = submit(tiny_campaign("waiting"), first);
  ASSERT_EQ(raw_status(waiting), 202) << waiting;
  // The first submitter has its two; the second may still submit, up to the server's three.
  const std::string third_of_first = submit(tiny_campaign("third"), first);
  EXPECT_EQ(raw_status(third_of_first), 429) << third_of_first;
  EXPECT_EQ(field_of(third_of_first), "queue");
  EXPECT_NE(body_of(third_of_first).value("error", "").find("--max-queue-per-submitter 2"), std::string::npos);
  const std::string of_second = submit(tiny_campaign("second"), second);
  EXPECT_EQ(raw_status(of_second), 202) << of_second;
  const std::string full = submit(tiny_campaign("full"), second);
  EXPECT_EQ(raw_status(full), 429) << full;
  EXPECT_EQ(field_of(full), "queue");
  EXPECT_NE(body_of(full).value("error", "").find("--max-queue 3"), std::string::npos) << full;
  const std::string run = raw_post(port, "/api/runs", small_run(2.0).dump(), second);
  EXPECT_EQ(raw_status(run), 429) << "a run counts as a campaign does: " << run;
  std::printf("queue limits: 3rd of one submitter %d, 4th of the server %d, a run then %d\n",
              raw_status(third_of_first), raw_status(full), raw_status(run));

  // Work that ends leaves the queue: a cancelled item makes room for its submitter again.
  EXPECT_EQ(del(port, "/api/campaigns/" + std::to_string(id_of(waiting))).status, 200);
  const std::string again = submit(tiny_campaign("third"), first);
  EXPECT_EQ(raw_status(again), 202) << again;
  for (const std::string& answer : {holding, of_second, again})
    del(port, "/api/campaigns/" + std::to_string(id_of(answer)));
}

// ---------------------------------------------------------------------------------------------
// Connections and answers.

TEST(HttpHardening, KeptAliveConnectionsServeInTurnAndARefusedBodyIsNeverARequest) {
  ScratchDir dir("keep_alive");
  ServeProcess server(dir.file("hvi.db"), dir.path() / "serve.log");
  const int port = server.port();
  const std::string health = "GET /api/health HTTP/1.1\r\n" + host_header(port) + "\r\n";

  // One connection, requests one after the other and two pipelined: each answered, in turn.
  RawConnection kept(port);
  kept.send(health);
  const std::string first = kept.answer();
  EXPECT_EQ(raw_status(first), 200);
  EXPECT_NE(first.find("Keep-Alive: timeout=2, max=19"), std::string::npos) << first;
  kept.send(health + "GET /api/campaigns HTTP/1.1\r\n" + host_header(port) + "\r\n");
  EXPECT_EQ(raw_status(kept.answer()), 200);
  const std::string listed = kept.answer();
  EXPECT_EQ(raw_status(listed), 200);
  EXPECT_TRUE(body_of(listed).contains("campaigns")) << listed;
  // Idle for its 2 s, the connection just ends (no 408 to a client that asked for nothing).
  std::string said;
  EXPECT_TRUE(kept.closed_by_server(4.0, &said));
  EXPECT_EQ(said, "");

  // At most 20 requests a connection: the 20th answer says Connection: close, and it closes.
  RawConnection counted(port);
  std::string last;
  for (int i = 0; i < 20; ++i) {
    counted.send(health);
    last = counted.answer();
    ASSERT_EQ(raw_status(last), 200) << i;
  }
  EXPECT_NE(last.find("Connection: close"), std::string::npos) << last;
  EXPECT_TRUE(counted.closed_by_server(2.0));

  // A request hidden in the body of a refused one (a cross-site text/plain form that carries a
  // whole JSON POST) is never read as a request: the connection ends after the refusal.
  const std::string inner =
      "POST /api/runs HTTP/1.1\r\n" + host_header(port) +
      "Content-Type: application/json\r\nContent-Length: " + std::to_string(small_run(2.0).dump().size()) + "\r\n\r\n" +
      small_run(2.0).dump();
  RawConnection smuggling(port);
  smuggling.send("POST /api/runs HTTP/1.1\r\n" + host_header(port) +
                 "Content-Type: text/plain\r\nContent-Length: " + std::to_string(inner.size()) + "\r\n\r\n" + inner);
  const std::string refused = smuggling.answer();
  EXPECT_EQ(raw_status(refused), 415) << refused;
  EXPECT_NE(refused.find("Connection: close"), std::string::npos) << refused;
  std::string after;
  EXPECT_TRUE(smuggling.closed_by_server(3.0, &after));
  EXPECT_EQ(after, "") << "the body was answered as a request";
  const json queue = get(port, "/api/health").doc()["queue"];
  EXPECT_EQ(queue["queued"].get<int>() + queue["running"].get<int>() + queue["done"].get<int>(), 0) << queue.dump();
}

TEST(HttpHardening, AnswersNameNoFolderOfTheServer) {
  ScratchDir dir("paths");
  const std::string db = fs::absolute(dir.file("hvi.db")).string();
  ServeProcess server(db, dir.path() / "serve.log");
  const int port = server.port();

  const Reply health = get(port, "/api/health");
  EXPECT_EQ(health.doc().value("db", ""), "hvi.db");
  EXPECT_EQ(health.body.find(dir.path().string()), std::string::npos) << health.body;

  // An unknown material names the file it looked for: as the client knows it, not where it is.
  json scene = small_run(2.0);
  scene["projectile"]["material"] = "no-such-material";
  const Reply refused = post(port, "/api/runs", scene.dump());
  EXPECT_EQ(refused.status, 400) << refused.body;
  EXPECT_EQ(refused.doc().value("field", ""), "projectile.material");
  EXPECT_NE(refused.body.find("no-such-material"), std::string::npos) << refused.body;
  EXPECT_EQ(refused.body.find(hvi::config_dir()), std::string::npos) << refused.body;
  EXPECT_EQ(refused.body.find(source_dir), std::string::npos) << refused.body;
}

// ---------------------------------------------------------------------------------------------
// The pieces.

// The status and field an ApiError-throwing call refuses with; {0, ""} when it does not.
template <typename F>
std::pair<int, std::string> refusal_of(F&& call) {
  try {
    call();
  } catch (const ApiError& e) {
    return {e.status, e.field};
  }
  return {0, ""};
}

TEST(MessageFraming, LengthsCodingsAndExpectations) {
  using hvi::server::check_framing;
  using hvi::server::FramingHeaders;
  constexpr std::size_t limit = 1u << 20;
  const auto lengths = [&](std::vector<std::string> values) {
    return refusal_of([&] { check_framing(FramingHeaders{values, {}, {}}, limit); });
  };
  using Refusal = std::pair<int, std::string>;
  EXPECT_EQ(lengths({"5"}), Refusal(0, ""));
  EXPECT_EQ(lengths({"5", "5"}), Refusal(0, ""));  // the same length twice says one thing
  EXPECT_EQ(lengths({"5, 5"}), Refusal(0, ""));
  EXPECT_EQ(lengths({"1048576"}), Refusal(0, ""));
  EXPECT_EQ(lengths({"5", "7"}), Refusal(400, "Content-Length"));
  EXPECT_EQ(lengths({"5, 7"}), Refusal(400, "Content-Length"));
  EXPECT_EQ(lengths({"1e3"}), Refusal(400, "Content-Length"));
  EXPECT_EQ(lengths({""}), Refusal(400, "Content-Length"));
  EXPECT_EQ(lengths({"-1"}), Refusal(413, "Content-Length"));
  EXPECT_EQ(lengths({"1048577"}), Refusal(413, "Content-Length"));
  EXPECT_EQ(lengths({"000000000000000000000000001"}), Refusal(0, ""));  // compared as a number
  EXPECT_EQ(lengths({"99999999999999999999999999"}), Refusal(413, "Content-Length"));

  const auto codings = [&](std::vector<std::string> te, std::vector<std::string> cl = {}) {
    return refusal_of([&] { check_framing(FramingHeaders{cl, te, {}}, limit); });
  };
  EXPECT_EQ(codings({"chunked"}), Refusal(0, ""));
  EXPECT_EQ(codings({"Chunked"}), Refusal(0, ""));
  EXPECT_EQ(codings({"chunked"}, {"2"}), Refusal(400, "Transfer-Encoding"));
  EXPECT_EQ(codings({"gzip"}), Refusal(501, "Transfer-Encoding"));
  EXPECT_EQ(codings({"gzip, chunked"}), Refusal(501, "Transfer-Encoding"));
  EXPECT_EQ(codings({"chunked", "chunked"}), Refusal(501, "Transfer-Encoding"));

  const auto expecting = [&](std::vector<std::string> expect) {
    return refusal_of([&] { check_framing(FramingHeaders{{}, {}, expect}, limit); });
  };
  EXPECT_EQ(expecting({"100-continue"}), Refusal(0, ""));
  EXPECT_EQ(expecting({"100-Continue"}), Refusal(0, ""));
  EXPECT_EQ(expecting({"something-else"}), Refusal(417, "Expect"));
}

TEST(OriginPolicy, HostAndOriginMustBeTheServiceOrAnAllowedSite) {
  using hvi::server::OriginPolicy;
  using Refusal = std::pair<int, std::string>;
  const auto check = [](const OriginPolicy& p, const std::string& host, const std::string& origin = "") {
    return refusal_of([&] { p.check(host, !origin.empty(), origin); });
  };
  const OriginPolicy loopback("127.0.0.1", 8080, {});
  for (const std::string host : {"127.0.0.1:8080", "localhost:8080", "[::1]:8080", "LocalHost:8080"})
    EXPECT_EQ(check(loopback, host), Refusal(0, "")) << host;
  for (const std::string host : {"evil.example:8080", "127.0.0.1:9090", "127.0.0.1", "localhost.evil.example:8080"})
    EXPECT_EQ(check(loopback, host), Refusal(403, "Host")) << host;
  EXPECT_EQ(check(loopback, ""), Refusal(400, "Host"));
  EXPECT_EQ(check(loopback, "127.0.0.1:8080", "http://127.0.0.1:8080"), Refusal(0, ""));
  EXPECT_EQ(check(loopback, "localhost:8080", "http://localhost:8080"), Refusal(0, ""));
  for (const std::string origin : {"http://evil.example", "null", "https://127.0.0.1:8080", "http://127.0.0.1:9090"})
    EXPECT_EQ(check(loopback, "127.0.0.1:8080", origin), Refusal(403, "Origin")) << origin;

  // Behind a reverse proxy: its public site.
  const OriginPolicy proxied("127.0.0.1", 8080, {"https://hvi.example.org"});
  EXPECT_EQ(check(proxied, "hvi.example.org"), Refusal(0, ""));
  EXPECT_EQ(check(proxied, "hvi.example.org:443"), Refusal(0, ""));
  EXPECT_EQ(check(proxied, "hvi.example.org", "https://hvi.example.org"), Refusal(0, ""));
  EXPECT_EQ(check(proxied, "hvi.example.org", "http://hvi.example.org"), Refusal(403, "Origin"));
  EXPECT_EQ(check(proxied, "other.example.org"), Refusal(403, "Host"));

  // Bound to every address: any IP literal on the port (no DNS name can be rebound to it).
  const OriginPolicy wildcard("0.0.0.0", 8080, {});
  EXPECT_EQ(check(wildcard, "10.1.2.3:8080", "http://10.1.2.3:8080"), Refusal(0, ""));
  EXPECT_EQ(check(wildcard, "[2001:db8::1]:8080"), Refusal(0, ""));
  EXPECT_EQ(check(wildcard, "10.1.2.3:9999"), Refusal(403, "Host"));
  EXPECT_EQ(check(wildcard, "evil.example:8080"), Refusal(403, "Host"));

  EXPECT_EQ(OriginPolicy::normalise_origin("HTTPS://Example.org/"), "https://example.org");
  EXPECT_EQ(OriginPolicy::normalise_origin("https://example.org:443"), "https://example.org");
  EXPECT_EQ(OriginPolicy::normalise_origin("http://example.org:8080"), "http://example.org:8080");
  EXPECT_EQ(OriginPolicy::normalise_origin("http://[::1]:8080"), "http://[::1]:8080");
  for (const std::string bad : {"example.org", "ftp://example.org", "http://example.org/path", "http://",
                                "http://example.org:0", "http://example.org:99999", "http://::1", "http://a@b"}) {
    try {
      OriginPolicy::normalise_origin(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const hvi::ConfigError& e) {
      EXPECT_EQ(e.field, "--allowed-origin") << bad;
    }
  }
}

TEST(TextLimits, EveryStringAndKeyIsHeldToItsSize) {
  using hvi::server::check_text_sizes;
  using hvi::server::max_text_bytes;
  using Refusal = std::pair<int, std::string>;
  const std::string at_limit(max_text_bytes, 'x'), over(max_text_bytes + 1, 'x');
  const auto refused = [](const json& doc) { return refusal_of([&] { check_text_sizes(doc); }); };
  EXPECT_EQ(refused({{"description", at_limit}}), Refusal(0, ""));
  EXPECT_EQ(refused({{"description", over}}), Refusal(400, "description"));
  EXPECT_EQ(refused({{"shield", {{"description", over}}}}), Refusal(400, "shield.description"));
  EXPECT_EQ(refused({{"blocks", json::array({json::object(), {{"name", over}}})}}), Refusal(400, "blocks[1].name"));
  EXPECT_EQ(refused({{"shield", {{std::string(200, 'k'), 1}}}}), Refusal(400, "shield"));
  EXPECT_EQ(refused(json(over)), Refusal(400, "body"));
}

TEST(PathRedaction, TheServersFoldersAreWrittenAsAClientKnowsThem) {
  ScratchDir dir("redaction");
  const std::string store = dir.file("hvi.db");
  const hvi::server::PathRedaction redact(store);
  EXPECT_EQ(redact(store + ": database disk image is malformed"), "hvi.db: database disk image is malformed");
  const std::string configs = fs::weakly_canonical(hvi::config_dir()).string();
  EXPECT_EQ(redact("unknown material \"x\" (no file " + configs + "/materials/x.json)"),
            "unknown material \"x\" (no file configs/materials/x.json)");
  // Other paths are the client's own text, or no folder of the server's: left as they are.
  EXPECT_EQ(redact("got '/etc/passwd'"), "got '/etc/passwd'");
  EXPECT_EQ(redact("/elsewhere" + dir.path().string() + "/x"), "/elsewhere" + dir.path().string() + "/x");
  EXPECT_EQ(redact(dir.path().string() + "x/y"), dir.path().string() + "x/y");
}

}  // namespace
