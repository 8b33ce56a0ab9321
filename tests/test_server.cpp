// The HTTP service (SPEC §7, issue 5), tested as a client sees it: `hvi serve` started as a child
// process on a free loopback port, spoken to over HTTP. A small real campaign end to end and
// compared with `hvi ble`; single runs and their reuse; malformed and hostile requests each with its
// status while the server stays healthy; 50 submissions at once; kill -9 mid-campaign and resume;
// cancel; and the page rendered by headless Chromium. Plus the store's v1 -> v2 migration. The
// server process and client helpers are serve_client.hpp's; slow clients, cross-site requests and
// the other limits of issue 14 are test_http_hardening.cpp's.
#include <gtest/gtest.h>
#include <httplib.h>
#include <zlib.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "campaign_spec.hpp"
#include "input_hash.hpp"
#include "run_key.hpp"
#include "run_store.hpp"
#include "serve_client.hpp"
#include "solver_build.hpp"

namespace {

using namespace hvi::serve_test;

std::int64_t count_rows(const std::string& db, const std::string& sql) {
  hvi::Database connection(db, 5s);
  hvi::Statement select(connection, sql);  // the tests' own constant SQL
  return select.step() ? select.column_int(0) : -1;
}

// Every bisection step of every campaign velocity is numbered 0..n-1 without a gap, each links a
// stored run, each stored run of the campaigns is linked by the steps that ran it, and no input hash
// is stored twice.
void expect_store_consistent(const std::string& db) {
  hvi::Database connection(db, 5s);
  hvi::Statement steps(connection,
                       "SELECT campaign_id, velocity_km_s, count(*), min(sequence), max(sequence) "
                       "FROM campaign_runs GROUP BY campaign_id, velocity_km_s");
  int groups = 0;
  while (steps.step()) {
    ++groups;
    const std::int64_t n = steps.column_int(2);
    EXPECT_EQ(steps.column_int(3), 0) << "campaign " << steps.column_int(0) << " v " << steps.column_double(1);
    EXPECT_EQ(steps.column_int(4), n - 1) << "campaign " << steps.column_int(0) << " v " << steps.column_double(1);
  }
  EXPECT_GT(groups, 0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM campaign_runs WHERE run_id NOT IN (SELECT id FROM runs)"), 0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) - count(DISTINCT input_hash) FROM runs"), 0);
}

// ---------------------------------------------------------------------------------------------

TEST(Server, CampaignOverHttpMatchesTheCommandLine) {
  ScratchDir dir("campaign");
  const std::string db = dir.file("hvi.db");
  ServeProcess server(db, dir.path() / "serve.log");
  const int port = server.port();

  const json health = get(port, "/api/health").doc();
  EXPECT_EQ(health.value("status", ""), "ok");

  const json campaign = tiny_campaign("tiny");
  const auto start = Clock::now();
  const Reply submitted = post(port, "/api/campaigns", campaign.dump());
  ASSERT_EQ(submitted.status, 202) << submitted.body;
  const std::int64_t id = submitted.doc().at("id").get<std::int64_t>();
  EXPECT_EQ(submitted.doc().value("state", ""), "queued");

  const json status =
      wait_for_state(port, "/api/campaigns/" + std::to_string(id), {"done", "error", "cancelled"}, 120s);
  const double campaign_s = seconds_since(start);
  ASSERT_EQ(status.value("state", ""), "done") << status.dump(2) << server.log();
  std::printf("tiny campaign over HTTP: %.2f s from POST to done\n", campaign_s);
  EXPECT_EQ(status["progress"]["velocities_total"], 2);
  EXPECT_EQ(status["progress"]["velocities_done"], 2);
  // The status says the mesh every run had: the shield scene's 1 mm (the campaign gives none), the
  // projectile at the shield's (rule off), no mesh check asked.
  EXPECT_EQ(status["shield_mesh_mm"], 1.0);
  EXPECT_EQ(status["projectile_elements_per_diameter"], 0.0);
  EXPECT_EQ(status["mesh_check"], false);
  ASSERT_EQ(status["velocities"].size(), 2u);
  int steps = 0;
  for (const json& v : status["velocities"]) {
    EXPECT_EQ(v["state"], "done");
    EXPECT_EQ(v["runs"].get<int>(), static_cast<int>(v["steps"].size()));
    steps += static_cast<int>(v["steps"].size());
    // A converged search: d_c inside its bracket, the bracket narrower than the tolerance.
    if (v["d_c_mm"].is_number()) {
      EXPECT_LT(v["d_no_fail_mm"].get<double>(), v["d_fail_mm"].get<double>());
      EXPECT_LE(v["d_fail_mm"].get<double>() - v["d_no_fail_mm"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(status["progress"]["runs"], steps);

  // The curve over HTTP is exactly `hvi ble --json` on the same file.
  const Reply ble = get(port, "/api/campaigns/" + std::to_string(id) + "/ble");
  ASSERT_EQ(ble.status, 200);
  const auto [ble_exit, ble_out] = run_command(std::string(HVI_BINARY) + " ble --db " + db + " --campaign " +
                                               std::to_string(id) + " --json 2>/dev/null");
  ASSERT_EQ(ble_exit, 0);
  EXPECT_EQ(ble.doc(), json::parse(ble_out));
  EXPECT_EQ(ble.doc()["velocities"].size(), 2u);

  const Reply svg = get(port, "/api/campaigns/" + std::to_string(id) + "/ble.svg");
  EXPECT_EQ(svg.status, 200);
  EXPECT_EQ(svg.content_type, "image/svg+xml");
  EXPECT_NE(svg.body.find("id=\"empirical\""), std::string::npos);
  int brackets = 0;
  for (const json& v : status["velocities"]) brackets += v["d_c_mm"].is_number();
  for (std::size_t at = svg.body.find("class=\"bracket\""); at != std::string::npos;
       at = svg.body.find("class=\"bracket\"", at + 1))
    --brackets;
  EXPECT_EQ(brackets, 0) << "one bracket drawn per velocity with a critical diameter";

  const Reply list = get(port, "/api/campaigns");
  ASSERT_EQ(list.status, 200);
  ASSERT_EQ(list.doc()["campaigns"].size(), 1u);
  EXPECT_EQ(list.doc()["campaigns"][0]["id"], id);

  // The command line on the same file while the server runs: the same document is the same
  // campaign, and every run is reused, none simulated again.
  const std::int64_t runs_before = count_rows(db, "SELECT count(*) FROM runs");
  std::ofstream(dir.file("tiny.json")) << campaign.dump(2);
  const auto [cli_exit, cli_out] = run_command(std::string(HVI_BINARY) + " campaign " + dir.file("tiny.json") +
                                               " --db " + db + " --out " + dir.file("cli_out") + " 2>&1");
  EXPECT_EQ(cli_exit, 0) << cli_out;
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"), runs_before);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM campaigns"), 1);

  // Submitting it again over HTTP: the same id, nothing queued (it is done).
  const Reply again = post(port, "/api/campaigns", campaign.dump());
  EXPECT_EQ(again.status, 202);
  EXPECT_EQ(again.doc().value("id", 0LL), id);
  EXPECT_EQ(again.doc().value("state", ""), "done");

  // One of the campaign's own runs submitted as a single run comes back done at once, the very
  // stored run (reused exactly as the command line reuses it).
  const hvi::CampaignSpec spec = hvi::campaign_from_json(campaign, "");
  const json first_step = status["velocities"][0]["steps"][0];
  const json scene = hvi::campaign_run_scene(spec, status["velocities"][0]["velocity_km_s"].get<double>(),
                                             first_step["diameter_mm"].get<double>());
  const Reply run = post(port, "/api/runs", scene.dump());
  ASSERT_EQ(run.status, 202) << run.body;
  EXPECT_EQ(run.doc().value("state", ""), "done");
  const Reply run_doc = get(port, "/api/runs/" + std::to_string(run.doc()["id"].get<std::int64_t>()));
  ASSERT_EQ(run_doc.status, 200);
  EXPECT_EQ(run_doc.doc()["run_id"], first_step["run_id"]);
  EXPECT_EQ(run_doc.doc()["outcome"], first_step["outcome"]);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"), runs_before);
  expect_store_consistent(db);
}

TEST(Server, SingleRunIsQueuedRunAndReportedAsHviRunJson) {
  ScratchDir dir("run");
  const std::string db = dir.file("hvi.db");
  ServeProcess server(db, dir.path() / "serve.log");
  const int port = server.port();

  const json scene = small_run(2.0);
  const Reply submitted = post(port, "/api/runs", scene.dump());
  ASSERT_EQ(submitted.status, 202) << submitted.body;
  const std::int64_t id = submitted.doc().at("id").get<std::int64_t>();
  EXPECT_EQ(submitted.doc()["input_hash"], hvi::define_run(scene).key);
  EXPECT_EQ(submitted.headers.find("Location")->second, "/api/runs/" + std::to_string(id));

  const json doc = wait_for_state(port, "/api/runs/" + std::to_string(id), {"done", "error", "cancelled"}, 60s);
  ASSERT_EQ(doc.value("state", ""), "done") << doc.dump(2) << server.log();
  // The `hvi run --json` document (SPEC §8), plus the request's own fields.
  for (const char* key : {"status", "outcome", "measurements", "energy_error", "stop_reason", "steps", "elements",
                          "particles", "wall_s", "run_id", "id", "state", "input_hash"})
    EXPECT_TRUE(doc.contains(key)) << key;

  // The same scene run by `hvi run --json` gives the same result.
  std::ofstream(dir.file("scene.json")) << scene.dump(2);
  const auto [exit_code, out] = run_command(std::string(HVI_BINARY) + " run " + dir.file("scene.json") +
                                            " --json --out " + dir.file("run_out") + " 2>/dev/null");
  ASSERT_LE(exit_code, 1);
  const json cli = json::parse(out);
  for (const char* key : {"status", "outcome", "stop_reason", "steps", "elements", "particles", "measurements"})
    EXPECT_EQ(doc[key], cli[key]) << key;

  // The same scene again is the same request; nothing runs twice.
  const Reply again = post(port, "/api/runs", scene.dump());
  EXPECT_EQ(again.status, 202);
  EXPECT_EQ(again.doc().value("id", 0LL), id);
  EXPECT_TRUE(again.doc().value("existing", false));
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"), 1);
}

// The runs behind a finished campaign's brackets, each by the run_id its step carries
// (GET /api/stored-runs/{id}), and the section picture of one: rendered by re-running it, then read
// from <db>.pictures/; one render at a time, and none above the server's run budget.
TEST(Server, StoredRunsAndTheirSectionPicturesAreServedByRunId) {
  ScratchDir dir("stored_runs");
  const std::string db = dir.file("hvi.db");
  auto server = std::make_unique<ServeProcess>(db, dir.path() / "serve.log");
  int port = server->port();
  const Reply submitted = post(port, "/api/campaigns", tiny_campaign("tiny").dump());
  ASSERT_EQ(submitted.status, 202) << submitted.body;
  const std::string campaign_path = "/api/campaigns/" + std::to_string(submitted.doc()["id"].get<std::int64_t>());
  const json status = wait_for_state(port, campaign_path, {"done", "error", "cancelled"}, 120s);
  ASSERT_EQ(status.value("state", ""), "done") << status.dump(2) << server->log();
  std::vector<json> steps;
  for (const json& v : status["velocities"]) {
    EXPECT_TRUE(v["empirical_d_c_mm"].is_number()) << v.dump();  // the page's column, from the status
    for (const json& step : v["steps"]) steps.push_back(step);
  }
  ASSERT_GE(steps.size(), 2u);

  for (const json& step : steps) {
    const Reply r = get(port, "/api/stored-runs/" + std::to_string(step["run_id"].get<std::int64_t>()));
    ASSERT_EQ(r.status, 200) << r.body;
    const json doc = r.doc();
    EXPECT_EQ(doc["id"], step["run_id"]);
    EXPECT_EQ(doc["outcome"], step["outcome"]);
    EXPECT_EQ(doc["status"], step["status"]);
    EXPECT_EQ(doc["stop_reason"], step["stop_reason"]);
    EXPECT_DOUBLE_EQ(doc["wall_s"].get<double>(), step["wall_s"].get<double>());
    EXPECT_NEAR(doc["input"]["projectile"]["diameter_mm"].get<double>(), step["diameter_mm"].get<double>(), 1e-9);
    EXPECT_EQ(doc.value("input_hash", "").size(), 64u);
    EXPECT_EQ(doc.value("solver_build", ""), hvi::solver_build());
    for (const char* key : {"evidence", "measurements", "steps", "elements", "particles", "energy_error", "stored_at"})
      EXPECT_TRUE(doc.contains(key)) << key;
    EXPECT_TRUE(doc["measurements"].is_object());
    if (doc["outcome"] == "perforation" || doc["outcome"] == "spall") {
      EXPECT_TRUE(doc["evidence"].is_object()) << "a failure comes with its evidence";
    }
    EXPECT_TRUE(doc["picture"].value("available", false)) << doc["picture"].dump();
  }
  for (const std::string bad : {"999999", "0", "abc", "-1", "01"}) {
    const Reply r = get(port, "/api/stored-runs/" + bad);
    EXPECT_EQ(r.status, 404) << bad << ": " << r.body;
    EXPECT_EQ(r.doc().value("field", ""), "id") << bad;
    EXPECT_EQ(get(port, "/api/stored-runs/" + bad + "/section.svg").status, 404) << bad;
  }
  EXPECT_EQ(post(port, "/api/stored-runs/1", "{}").status, 405);

  // The picture of the last run: rendered the first time, the file after.
  const json run = get(port, "/api/stored-runs/" + std::to_string(steps.back()["run_id"].get<std::int64_t>())).doc();
  const std::string url = run["picture"]["url"];
  EXPECT_EQ(url, "/api/stored-runs/" + std::to_string(run["id"].get<std::int64_t>()) + "/section.svg");
  EXPECT_FALSE(run["picture"]["cached"].get<bool>());
  const fs::path kept = fs::path(db + ".pictures") / (run["input_hash"].get<std::string>() + ".svg");
  EXPECT_FALSE(fs::exists(kept));
  auto start = Clock::now();
  const Reply first = get(port, url);
  const double rendered_s = seconds_since(start);
  ASSERT_EQ(first.status, 200) << first.body;
  EXPECT_EQ(first.content_type, "image/svg+xml");
  EXPECT_TRUE(first.body.rfind("<?xml", 0) == 0 || first.body.rfind("<svg", 0) == 0) << first.body.substr(0, 200);
  EXPECT_NE(first.body.find("<svg"), std::string::npos);
  EXPECT_NE(first.body.find(run["input"]["name"].get<std::string>()), std::string::npos) << "the scene's title";
  EXPECT_EQ(first.headers.find("X-Hvi-Picture")->second, "rendered");
  ASSERT_TRUE(fs::exists(kept));
  EXPECT_EQ(read_text(kept), first.body);
  start = Clock::now();
  const Reply second = get(port, url);
  const double cached_s = seconds_since(start);
  EXPECT_EQ(second.status, 200);
  EXPECT_EQ(second.body, first.body);
  EXPECT_EQ(second.headers.find("X-Hvi-Picture")->second, "cached");
  std::printf("section picture of a %.3f s run: %.3f s rendered, %.3f s from the cache\n", run["wall_s"].get<double>(),
              rendered_s, cached_s);
  // Served from the file indeed: what the file says is what comes back.
  const std::string marker = "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"marker\"/>";
  std::ofstream(kept) << marker;
  EXPECT_EQ(get(port, url).body, marker);
  std::ofstream(kept) << first.body;
  EXPECT_TRUE(
      get(port, "/api/stored-runs/" + std::to_string(run["id"].get<std::int64_t>())).doc()["picture"]["cached"]);

  // One render at a time: while a run of seconds is re-run for its picture, a second picture is
  // refused (429, field "picture") and everything else is answered at once.
  json slow = slow_campaign("slow")["shield"];
  slow["projectile"]["diameter_mm"] = 1.0;
  slow["projectile"]["velocity_km_s"] = 0.5;
  slow["output"]["pictures"] = false;
  slow["output"]["hdf5"] = false;
  const Reply queued = post(port, "/api/runs", slow.dump());
  ASSERT_EQ(queued.status, 202) << queued.body;
  const json slow_done = wait_for_state(port, "/api/runs/" + std::to_string(queued.doc()["id"].get<std::int64_t>()),
                                        {"done", "error"}, 120s);
  ASSERT_EQ(slow_done.value("state", ""), "done") << slow_done.dump(2);
  const std::string slow_url =
      "/api/stored-runs/" + std::to_string(slow_done["run_id"].get<std::int64_t>()) + "/section.svg";
  const std::string other_url =
      "/api/stored-runs/" + std::to_string(steps.front()["run_id"].get<std::int64_t>()) + "/section.svg";
  Reply slow_picture;
  std::thread rendering([&] { slow_picture = get(port, slow_url); });
  std::this_thread::sleep_for(
      std::chrono::milliseconds(static_cast<int>(std::min(1000.0, 250 * slow_done["wall_s"].get<double>()))));
  start = Clock::now();
  const Reply refused = get(port, other_url);
  const Reply health = get(port, "/api/health");
  const double answered_s = seconds_since(start);
  rendering.join();
  EXPECT_EQ(slow_picture.status, 200) << slow_picture.body;
  EXPECT_EQ(refused.status, 429) << refused.body;
  EXPECT_EQ(refused.doc().value("field", ""), "picture");
  EXPECT_EQ(refused.headers.count("Retry-After"), 1u);
  EXPECT_EQ(health.status, 200);
  EXPECT_LT(answered_s, 1.0);
  std::printf("picture of a %.2f s run rendered while another was refused in %.3f s\n",
              slow_done["wall_s"].get<double>(), answered_s);

  // Above the run budget no run is re-run for its picture (422, nothing kept); kept ones still show.
  server.reset();
  server =
      std::make_unique<ServeProcess>(db, dir.path() / "serve2.log", std::vector<std::string>{"--max-run-cost", "1"});
  port = server->port();
  const std::string front = "/api/stored-runs/" + std::to_string(steps.front()["run_id"].get<std::int64_t>());
  const json over = get(port, front).doc();
  EXPECT_FALSE(over["picture"].value("available", true));
  EXPECT_NE(over["picture"].value("reason", "").find("budget"), std::string::npos) << over["picture"].dump();
  const Reply refused_budget = get(port, front + "/section.svg");
  EXPECT_EQ(refused_budget.status, 422) << refused_budget.body;
  EXPECT_NE(refused_budget.doc().value("error", "").find("budget"), std::string::npos) << refused_budget.body;
  EXPECT_FALSE(fs::exists(fs::path(db + ".pictures") / (over["input_hash"].get<std::string>() + ".svg")));
  EXPECT_EQ(get(port, url).body, first.body);
}

TEST(Server, BadAndHostileRequestsGetTheirStatusAndTheServerStaysHealthy) {
  ScratchDir dir("hostile");
  const std::string db = dir.file("hvi.db");
  const std::string token = "s3cret-token";
  ServeProcess server(db, dir.path() / "serve.log", {"--token", token});
  const int port = server.port();
  const httplib::Headers auth = {{"Authorization", "Bearer " + token}};

  // Each answer is a JSON error naming the field; the field is checked where the case has one.
  auto expect_error = [&](const Reply& r, int status, const std::string& field, const std::string& what) {
    EXPECT_EQ(r.status, status) << what << ": " << r.body;
    const json body = r.doc();
    ASSERT_TRUE(body.is_object()) << what << ": " << r.body;
    EXPECT_TRUE(body.contains("error") && body["error"].is_string()) << what;
    EXPECT_TRUE(body.contains("field")) << what;
    if (!field.empty()) {
      EXPECT_EQ(body.value("field", json()).is_string() ? body["field"].get<std::string>() : "", field)
          << what << ": " << r.body;
    }
  };
  const json good = tiny_campaign("good");
  auto with = [&](const std::string& key, const json& value) {
    json doc = good;
    doc[key] = value;
    return doc.dump();
  };

  // The token.
  expect_error(post(port, "/api/campaigns", good.dump()), 401, "Authorization", "no token");
  expect_error(post(port, "/api/campaigns", good.dump(), {{"Authorization", "Bearer wrong"}}), 401, "Authorization",
               "wrong token");
  expect_error(post(port, "/api/campaigns", good.dump(), {{"Authorization", "Basic " + token}}), 401, "Authorization",
               "not bearer");
  expect_error(del(port, "/api/campaigns/1"), 401, "Authorization", "delete without token");
  EXPECT_EQ(get(port, "/api/campaigns").status, 200);  // reading needs no token

  // Malformed JSON, wrong types, out of range, unknown keys, huge numbers.
  expect_error(post(port, "/api/campaigns", "{\"name\": ", auth), 400, "body", "truncated JSON");
  expect_error(post(port, "/api/campaigns", "", auth), 400, "body", "empty body");
  expect_error(post(port, "/api/campaigns", "not json at all", auth), 400, "body", "not JSON");
  expect_error(post(port, "/api/campaigns", "\"a string\"", auth), 400, "campaign", "not an object");
  expect_error(post(port, "/api/campaigns", std::string("{\"name\": \"\xff\xfe\"}"), auth), 400, "body",
               "invalid UTF-8");
  expect_error(post(port, "/api/campaigns", std::string(100000, '[') + std::string(100000, ']'), auth), 400, "body",
               "deep nesting");
  {
    std::string huge = good.dump();
    huge.replace(huge.find("\"tolerance_mm\":1.0"), std::string("\"tolerance_mm\":1.0").size(),
                 "\"tolerance_mm\":1e400");
    expect_error(post(port, "/api/campaigns", huge, auth), 400, "body", "number beyond double");
  }
  expect_error(post(port, "/api/campaigns", with("tolerance_mm", 1e300), auth), 400, "tolerance_mm", "huge tolerance");
  expect_error(post(port, "/api/campaigns", with("velocities_km_s", {3, 1e300}), auth), 400, "velocities_km_s[1]",
               "huge velocity");
  expect_error(post(port, "/api/campaigns", with("diameter_bracket_mm", {-1, 4}), auth), 400, "diameter_bracket_mm[0]",
               "negative diameter");
  expect_error(post(port, "/api/campaigns", with("tolerance_mm", "small"), auth), 400, "tolerance_mm",
               "string for a number");
  expect_error(post(port, "/api/campaigns", with("velocities_km_s", 7), auth), 400, "velocities_km_s",
               "number for a list");
  expect_error(post(port, "/api/campaigns", with("colour", "red"), auth), 400, "colour", "unknown key");
  expect_error(post(port, "/api/campaigns", with("mesh_check", "yes"), auth), 400, "mesh_check", "string for a flag");
  expect_error(post(port, "/api/campaigns", with("min_elements_per_diameter", 8), auth), 400,
               "min_elements_per_diameter", "the replaced mesh rule");
  expect_error(post(port, "/api/campaigns", with("name", "../../etc"), auth), 400, "name", "path in a name");
  {
    json doc = good;
    doc["shield"]["target"]["thickness_mm"] = -4.4;
    expect_error(post(port, "/api/campaigns", doc.dump(), auth), 400, "shield.target.thickness_mm",
                 "negative thickness");
  }
  // Shield paths may only name scenes in the server's configs.
  expect_error(post(port, "/api/campaigns", with("shield", "/etc/passwd"), auth), 400, "shield",
               "absolute shield path");
  expect_error(post(port, "/api/campaigns", with("shield", "../../../../../../etc/passwd"), auth), 400, "shield",
               "shield path out of configs");
  expect_error(post(port, "/api/campaigns", with("shield", "../scenes/nothing.json"), auth), 400, "shield",
               "missing shield file");
  expect_error(post(port, "/api/campaigns", with("shield", 42), auth), 400, "shield", "number for a shield");

  // Runs.
  {
    json scene = small_run(2.0);
    scene["projectile"]["diameter_mm"] = -2.0;
    expect_error(post(port, "/api/runs", scene.dump(), auth), 400, "projectile.diameter_mm", "negative diameter");
    scene["projectile"]["diameter_mm"] = "big";
    expect_error(post(port, "/api/runs", scene.dump(), auth), 400, "projectile.diameter_mm", "string diameter");
    scene = small_run(2.0);
    scene["mesh"]["size_mm"] = 1e308;
    expect_error(post(port, "/api/runs", scene.dump(), auth), 400, "mesh.size_mm", "huge mesh size");
    expect_error(post(port, "/api/runs", "[1, 2, 3]", auth), 400, "body", "array for a scene");
  }

  // Bodies over 1 MiB: declared (Content-Length: refused on the head) and streamed (chunked, no
  // length: refused where the limit is reached).
  const std::string big(1u << 20 | 1u, ' ');
  expect_error(post(port, "/api/campaigns", big, auth), 413, "Content-Length", "body over 1 MiB");
  {
    httplib::Client c = client(port);
    std::size_t sent = 0;
    const Reply r = reply_of(c.Post(
        "/api/runs", auth,
        [&](std::size_t, httplib::DataSink& sink) {
          const std::string chunk(64 * 1024, ' ');
          if (sent < (2u << 20)) {
            sink.write(chunk.data(), chunk.size());
            sent += chunk.size();
          } else {
            sink.done();
          }
          return true;
        },
        "application/json"));
    // The server stops reading at the limit; it answers 413 (or closes before the client reads it).
    EXPECT_TRUE(r.status == 413 || r.status == 0) << r.status << " " << r.body;
    if (r.status == 413) {
      EXPECT_EQ(r.doc().value("field", ""), "body");
    }
  }
  {
    httplib::Client c = client(port);
    httplib::MultipartFormDataItems items = {{"file", good.dump(), "c.json", "application/json"}};
    expect_error(reply_of(c.Post("/api/campaigns", auth, items)), 415, "Content-Type", "multipart body");
  }

  // Ids and paths: anything that is not a stored id is 404, whatever it tries.
  for (const std::string path :
       {"/api/campaigns/1", "/api/campaigns/abc", "/api/campaigns/0", "/api/campaigns/-1", "/api/campaigns/007",
        "/api/campaigns/1e3", "/api/campaigns/99999999999999999999999", "/api/campaigns/1%20OR%201=1",
        "/api/campaigns/1;DROP%20TABLE%20runs", "/api/campaigns/..%2F..%2Fetc%2Fpasswd", "/api/campaigns/%00",
        "/api/campaigns/1/ble", "/api/campaigns/x/ble.svg", "/api/runs/1", "/api/runs/'1'", "/api/nothing",
        "/etc/passwd", "/api/campaigns/", "/api//campaigns"}) {
    const Reply r = get(port, path);
    EXPECT_EQ(r.status, 404) << path << ": " << r.body;
    EXPECT_TRUE(r.doc().contains("error")) << path;
  }
  for (const std::string page : {"/?campaign=../../etc/passwd", "/?campaign=1", "/?campaign=%3Cscript%3E"}) {
    const Reply r = get(port, page);  // the page, in HTML, says so
    EXPECT_EQ(r.status, 404) << page;
    EXPECT_NE(r.body.find("no campaign"), std::string::npos) << page;
    // Escaped, not echoed as markup: the page's own script is the only one.
    EXPECT_EQ(r.body.find("<script>"), r.body.rfind("<script>")) << page;
    EXPECT_EQ(r.body.find("'<script>"), std::string::npos) << page;
  }

  // Wrong methods: 405 with the methods that are allowed.
  {
    httplib::Client c = client(port);
    const Reply put = reply_of(c.Put("/api/campaigns", auth, "{}", "application/json"));
    expect_error(put, 405, "method", "PUT on campaigns");
    EXPECT_EQ(put.headers.find("Allow")->second, "GET, HEAD, POST, OPTIONS");
    expect_error(reply_of(c.Patch("/api/runs/1", auth, "{}", "application/json")), 405, "method", "PATCH on a run");
    expect_error(del(port, "/api/health", auth), 405, "method", "DELETE on health");
    expect_error(post(port, "/api/campaigns/1/ble", "{}", auth), 405, "method", "POST on ble");
    expect_error(get(port, "/api/runs"), 405, "method", "GET on runs");
    const std::string trace = raw_exchange(
        port, "TRACE /api/health HTTP/1.1\r\n" + host_header(port) + "Authorization: Bearer " + token + "\r\n\r\n");
    EXPECT_EQ(raw_status(trace), 405) << trace;
  }

  // Garbage on the wire: refused, connection closed, nothing else disturbed.
  EXPECT_EQ(raw_status(raw_exchange(port, "GARBAGE\r\n\r\n")), 400);
  EXPECT_EQ(raw_status(raw_exchange(port, "GET /api/health HTTP/9.9\r\n\r\n")), 400);
  raw_exchange(port, "POST /api/campaigns HTTP/1.1\r\n" + host_header(port) + "Content-Length: 1000\r\n\r\n{\"na",
               false);
  EXPECT_EQ(
      raw_status(raw_exchange(port, "GET /" + std::string(20000, 'a') + " HTTP/1.1\r\n" + host_header(port) + "\r\n")),
      414);

  // Still healthy, nothing was written, and a good request still works.
  ASSERT_TRUE(server.alive()) << server.log();
  const Reply health = get(port, "/api/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.doc().value("status", ""), "ok");
  EXPECT_TRUE(health.doc().value("token_required", false));
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM campaigns"), 0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM run_requests"), 0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM work_queue"), 0);
  const Reply accepted = post(port, "/api/campaigns", good.dump(), auth);
  EXPECT_EQ(accepted.status, 202) << accepted.body;
  const json done = wait_for_state(port, "/api/campaigns/" + std::to_string(accepted.doc().value("id", 0LL)),
                                   {"done", "error", "cancelled"}, 120s);
  EXPECT_EQ(done.value("state", ""), "done");
}

TEST(Server, FiftyConcurrentSubmissionsAreAllAcceptedAndAllFinish) {
  ScratchDir dir("fifty");
  const std::string db = dir.file("hvi.db");
  // All fifty come from one address: its share of the queue (20 by default) is raised for them.
  ServeProcess server(db, dir.path() / "serve.log", {"--max-queue-per-submitter", "50"});
  const int port = server.port();

  // Even submitters post campaigns (distinct names, the same runs: the first to need a run
  // simulates it, the others reuse it); odd ones post one of five scenes, each five times.
  constexpr int submitters = 50;
  std::vector<Reply> replies(submitters);
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  for (int i = 0; i < submitters; ++i)
    threads.emplace_back([&, i] {
      replies[i] = i % 2 == 0 ? post(port, "/api/campaigns", tiny_campaign("burst-" + std::to_string(i)).dump())
                              : post(port, "/api/runs", small_run(1.5 + 0.25 * (i / 2 % 5)).dump());
    });
  for (std::thread& t : threads) t.join();

  std::set<std::int64_t> campaign_ids, run_ids;
  for (int i = 0; i < submitters; ++i) {
    ASSERT_EQ(replies[i].status, 202) << i << ": " << replies[i].body;
    (i % 2 == 0 ? campaign_ids : run_ids).insert(replies[i].doc().at("id").get<std::int64_t>());
  }
  EXPECT_EQ(campaign_ids.size(), 25u);  // 25 distinct documents
  EXPECT_EQ(run_ids.size(), 5u);  // 5 distinct scenes: equal ones are one request

  std::optional<json> first_curve;
  for (const std::int64_t id : campaign_ids) {
    const json status =
        wait_for_state(port, "/api/campaigns/" + std::to_string(id), {"done", "error", "cancelled"}, 180s);
    ASSERT_EQ(status.value("state", ""), "done") << id << ": " << status.dump(2) << server.log();
    // Every campaign found the same brackets: they are the same runs.
    json curve = json::array();
    for (const json& v : status["velocities"]) curve.push_back({v["d_no_fail_mm"], v["d_fail_mm"]});
    if (!first_curve) first_curve = curve;
    EXPECT_EQ(curve, *first_curve) << id;
  }
  std::set<std::int64_t> stored_runs;
  for (const std::int64_t id : run_ids) {
    const json status = wait_for_state(port, "/api/runs/" + std::to_string(id), {"done", "error", "cancelled"}, 120s);
    ASSERT_EQ(status.value("state", ""), "done") << id << ": " << status.dump(2);
    // Finished with a result: ok, or an error the solver reports (coarse meshes do), never none.
    EXPECT_TRUE(status.value("status", "") == "ok" || status.value("status", "") == "error") << status.dump(2);
    EXPECT_TRUE(status.contains("stop_reason")) << status.dump(2);
    stored_runs.insert(status.at("run_id").get<std::int64_t>());
  }
  std::printf("50 submissions: all finished %.2f s after the first\n", seconds_since(start));
  EXPECT_EQ(stored_runs.size(), 5u);
  // Every stored run is one a campaign step or a request points to: nothing ran twice.
  EXPECT_EQ(count_rows(db,
                       "SELECT count(*) FROM runs WHERE id NOT IN (SELECT run_id FROM campaign_runs) "
                       "AND id NOT IN (SELECT run_id FROM run_requests WHERE run_id IS NOT NULL)"),
            0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM work_queue WHERE state NOT IN ('done')"), 0);
  expect_store_consistent(db);
  EXPECT_EQ(get(port, "/api/health").status, 200);
}

// A campaign long enough to be killed in the middle: four velocities on a 0.4 mm mesh, tolerance
// 0.25 mm (about 15 runs of a few tenths of a second each, 3 s on 2 cores).
json killable_campaign() {
  json shield = monolithic_scene();
  shield["mesh"]["size_mm"] = 0.4;
  return {{"name", "killable"},
          {"shield", shield},
          {"velocities_km_s", {2, 3, 4, 5}},
          {"diameter_bracket_mm", {0.5, 4}},
          {"tolerance_mm", 0.25},
          {"projectile_elements_per_diameter", 0}};
}

TEST(Server, KilledMidCampaignTheRestartedServerCompletesItWithEveryRunStoredOnce) {
  ScratchDir dir("kill");
  const std::string db = dir.file("hvi.db");
  const json campaign = killable_campaign();
  std::int64_t id = 0;
  std::int64_t runs_at_kill = 0;
  {
    ServeProcess server(db, dir.path() / "serve1.log");
    const Reply submitted = post(server.port(), "/api/campaigns", campaign.dump());
    ASSERT_EQ(submitted.status, 202) << submitted.body;
    id = submitted.doc().at("id").get<std::int64_t>();
    // Kill once a few runs are stored and the campaign is still going.
    const auto start = Clock::now();
    while (seconds_since(start) < 120) {
      runs_at_kill = count_rows(db, "SELECT count(*) FROM campaign_runs");
      if (runs_at_kill >= 3) break;
      std::this_thread::sleep_for(20ms);
    }
    const int status = server.kill(SIGKILL);
    ASSERT_TRUE(WIFSIGNALED(status));
    ASSERT_GE(runs_at_kill, 3);
    std::printf("killed with %lld runs stored\n", static_cast<long long>(runs_at_kill));
  }
  const std::int64_t runs_after_kill = count_rows(db, "SELECT count(*) FROM campaign_runs");
  ASSERT_EQ(count_rows(db, "SELECT count(*) FROM work_queue WHERE state = 'running'"), 1)
      << "the campaign must have been killed while running";
  ASSERT_NE(hvi::RunStore(db).get_campaign(id)->state, hvi::CampaignState::done);

  ServeProcess restarted(db, dir.path() / "serve2.log");
  const json status =
      wait_for_state(restarted.port(), "/api/campaigns/" + std::to_string(id), {"done", "error", "cancelled"}, 180s);
  ASSERT_EQ(status.value("state", ""), "done") << status.dump(2) << restarted.log();
  EXPECT_NE(restarted.log().find("resuming 1 work item"), std::string::npos) << restarted.log();
  EXPECT_GT(status["progress"]["runs"].get<std::int64_t>(), runs_after_kill);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM work_queue WHERE state = 'done'"), 1);
  expect_store_consistent(db);
  // Every stored run belongs to a step: the runs in flight at the kill were run again once, not twice.
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"),
            count_rows(db, "SELECT count(DISTINCT run_id) FROM campaign_runs"));

  // The resumed campaign is the campaign that was never interrupted: the command line on a fresh
  // file takes the same steps to the same brackets.
  std::ofstream(dir.file("killable.json")) << campaign.dump(2);
  const auto [cli_exit, cli_out] =
      run_command(std::string(HVI_BINARY) + " campaign " + dir.file("killable.json") + " --db " + dir.file("fresh.db") +
                  " --out " + dir.file("cli_out") + " 2>&1");
  ASSERT_EQ(cli_exit, 0) << cli_out;
  const json fresh =
      json::parse(run_command(std::string(HVI_BINARY) + " ble --json --db " + dir.file("fresh.db")).second);
  const json resumed = get(restarted.port(), "/api/campaigns/" + std::to_string(id) + "/ble").doc();
  ASSERT_EQ(fresh["velocities"].size(), resumed["velocities"].size());
  for (std::size_t i = 0; i < fresh["velocities"].size(); ++i) {
    const json& a = fresh["velocities"][i];
    const json& b = resumed["velocities"][i];
    EXPECT_EQ(a["d_no_fail_mm"], b["d_no_fail_mm"]) << a["velocity_km_s"];
    EXPECT_EQ(a["d_fail_mm"], b["d_fail_mm"]) << a["velocity_km_s"];
    EXPECT_EQ(a["runs"], b["runs"]) << a["velocity_km_s"];
  }
}

TEST(Server, CancelStopsRunningSolvesPromptlyAndKeepsStoredRuns) {
  ScratchDir dir("cancel");
  const std::string db = dir.file("hvi.db");
  ServeProcess server(db, dir.path() / "serve.log", {"--workers", "1"});
  const int port = server.port();

  const Reply running = post(port, "/api/campaigns", slow_campaign("slow").dump());
  ASSERT_EQ(running.status, 202);
  const std::string path = "/api/campaigns/" + std::to_string(running.doc()["id"].get<std::int64_t>());
  // With one worker, a second campaign waits in the queue; cancelling it there means it never runs.
  const Reply waiting = post(port, "/api/campaigns", tiny_campaign("waiting").dump());
  ASSERT_EQ(waiting.status, 202);
  const std::string waiting_path = "/api/campaigns/" + std::to_string(waiting.doc()["id"].get<std::int64_t>());
  const Reply dequeued = del(port, waiting_path);
  EXPECT_EQ(dequeued.status, 200) << dequeued.body;
  EXPECT_EQ(dequeued.doc().value("state", ""), "cancelled");

  // Wait for the first stored runs; the next ones are then mid-solve.
  json before;
  const auto start = Clock::now();
  while (seconds_since(start) < 120) {
    before = get(port, path).doc();
    if (before["progress"].value("runs", 0) >= 1) break;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GE(before["progress"].value("runs", 0), 1) << before.dump(2);
  const double one_run_s = before["velocities"][0]["steps"].empty()
                               ? before["velocities"][1]["steps"][0]["wall_s"].get<double>()
                               : before["velocities"][0]["steps"][0]["wall_s"].get<double>();
  const auto cancelled_at = Clock::now();
  const Reply cancel = del(port, path);
  EXPECT_EQ(cancel.status, 202) << cancel.body;
  EXPECT_EQ(cancel.doc().value("state", ""), "cancelling");
  const json after = wait_for_state(port, path, {"cancelled", "done", "error"}, 60s);
  const double stop_s = seconds_since(cancelled_at);
  std::printf("cancel: stopped %.2f s after DELETE (one run takes %.2f s)\n", stop_s, one_run_s);
  EXPECT_EQ(after.value("state", ""), "cancelled");
  EXPECT_LT(stop_s, std::max(1.0, 0.5 * one_run_s)) << "the running solves did not stop promptly";

  // The stored runs stay, as they were; the cancelled campaign resumes from them when resubmitted.
  std::map<double, json> steps_before;
  for (const json& v : before["velocities"]) steps_before[v["velocity_km_s"].get<double>()] = v["steps"];
  for (const json& v : after["velocities"]) {
    const json& was = steps_before[v["velocity_km_s"].get<double>()];
    ASSERT_GE(v["steps"].size(), was.size());
    for (std::size_t i = 0; i < was.size(); ++i) EXPECT_EQ(v["steps"][i]["run_id"], was[i]["run_id"]);
  }
  EXPECT_EQ(get(port, waiting_path).doc().value("state", ""), "cancelled");
  EXPECT_EQ(get(port, waiting_path).doc()["progress"].value("runs", -1), 0);

  const Reply resumed = post(port, "/api/campaigns", slow_campaign("slow").dump());
  EXPECT_EQ(resumed.status, 202);
  EXPECT_EQ(resumed.doc().value("id", 0LL), running.doc()["id"].get<std::int64_t>());
  EXPECT_EQ(wait_for_state(port, path, {"running"}, 30s).value("state", ""), "running");
  // Cancelled and at once submitted again (while its solves may still be stopping): it runs again.
  EXPECT_EQ(del(port, path).status, 202);
  const Reply resubmitted = post(port, "/api/campaigns", slow_campaign("slow").dump());
  EXPECT_EQ(resubmitted.status, 202);
  EXPECT_EQ(resubmitted.doc().value("state", ""), "queued");
  std::this_thread::sleep_for(300ms);  // past the stop
  EXPECT_EQ(wait_for_state(port, path, {"running"}, 30s).value("state", ""), "running") << server.log();
  EXPECT_EQ(del(port, path).status, 202);
  EXPECT_EQ(wait_for_state(port, path, {"cancelled"}, 30s).value("state", ""), "cancelled");
  expect_store_consistent(db);

  // A queued run request cancelled the same way.
  const Reply run = post(port, "/api/runs", small_run(3.0).dump());
  ASSERT_EQ(run.status, 202);
  const Reply run_cancel = del(port, "/api/runs/" + std::to_string(run.doc()["id"].get<std::int64_t>()));
  EXPECT_TRUE(run_cancel.status == 200 || run_cancel.status == 202) << run_cancel.body;
  const json run_after = wait_for_state(port, "/api/runs/" + std::to_string(run.doc()["id"].get<std::int64_t>()),
                                        {"cancelled", "done"}, 30s);
  // Cancelled unless it had already finished (the coarse run takes a fraction of a second).
  EXPECT_TRUE(run_after.value("state", "") == "cancelled" || run_after.value("state", "") == "done")
      << run_after.dump(2);
}

// Chromium's screenshot, decoded: 8-bit RGB or RGBA, not interlaced (what it writes).
struct Image {
  int width = 0, height = 0;
  std::vector<std::array<unsigned char, 3>> pixels;
};

std::optional<Image> read_png(const std::string& path) {
  const std::string file = read_text(path);
  if (file.size() < 8 || file.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return std::nullopt;
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(file[at])) << 24) | (std::uint32_t(std::uint8_t(file[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(file[at + 2])) << 8) | std::uint32_t(std::uint8_t(file[at + 3]));
  };
  Image image;
  int channels = 0;
  std::string compressed;
  for (std::size_t at = 8; at + 8 <= file.size();) {
    const std::uint32_t length = be32(at);
    const std::string type = file.substr(at + 4, 4);
    if (at + 12 + length > file.size()) return std::nullopt;
    if (type == "IHDR") {
      image.width = static_cast<int>(be32(at + 8));
      image.height = static_cast<int>(be32(at + 12));
      const int depth = std::uint8_t(file[at + 16]), colour = std::uint8_t(file[at + 17]),
                interlace = std::uint8_t(file[at + 20]);
      if (depth != 8 || interlace != 0 || (colour != 2 && colour != 6)) return std::nullopt;
      channels = colour == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      compressed += file.substr(at + 8, length);
    }
    at += 12 + length;
  }
  if (channels == 0) return std::nullopt;
  const std::size_t stride = static_cast<std::size_t>(image.width) * channels;
  std::vector<unsigned char> raw((stride + 1) * image.height);
  uLongf raw_size = raw.size();
  if (uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(compressed.data()), compressed.size()) != Z_OK)
    return std::nullopt;
  // Undo the per-row filters (PNG spec §9).
  std::vector<unsigned char> previous(stride, 0), row(stride);
  for (int y = 0; y < image.height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* in = &raw[y * (stride + 1) + 1];
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= std::size_t(channels) ? row[x - channels] : 0, b = previous[x],
                c = x >= std::size_t(channels) ? previous[x - channels] : 0;
      int predictor = 0;
      switch (filter) {
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: break;
      }
      row[x] = static_cast<unsigned char>(in[x] + predictor);
    }
    for (int x = 0; x < image.width; ++x)
      image.pixels.push_back({row[x * channels], row[x * channels + 1], row[x * channels + 2]});
    previous = row;
  }
  return image;
}

int pixels_near(const Image& image, int r, int g, int b, int tolerance) {
  int n = 0;
  for (const auto& p : image.pixels)
    if (std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance && std::abs(p[2] - b) <= tolerance) ++n;
  return n;
}

TEST(Server, PageRenderedByHeadlessChromiumShowsTheBlePlot) {
  const std::string chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "no " << chromium << " (Debian package chromium)";
  ScratchDir dir("page");
  const std::string db = dir.file("hvi.db");
  ServeProcess server(db, dir.path() / "serve.log");
  const int port = server.port();
  const Reply submitted = post(port, "/api/campaigns", tiny_campaign("plotted").dump());
  ASSERT_EQ(submitted.status, 202);
  const std::int64_t id = submitted.doc()["id"].get<std::int64_t>();
  const json status = wait_for_state(port, "/api/campaigns/" + std::to_string(id), {"done", "error"}, 120s);
  ASSERT_EQ(status.value("state", ""), "done");
  int brackets = 0;
  for (const json& v : status["velocities"]) brackets += v["d_c_mm"].is_number();
  ASSERT_GT(brackets, 0);

  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/?campaign=" + std::to_string(id);
  const std::string browser = chromium +
                              " --headless --no-sandbox --disable-gpu --disable-background-networking "
                              "--disable-component-update --no-first-run --user-data-dir=" +
                              dir.file("profile") + " --window-size=1100,1000 ";
  // The DOM as Chromium parsed it: the campaign listed, the plot inline with its empirical curve and
  // one bracket per velocity that has a critical diameter.
  const auto [dom_exit, dom] = run_command(browser + "--dump-dom '" + url + "' 2>/dev/null");
  ASSERT_EQ(dom_exit, 0);
  EXPECT_NE(dom.find("<table id=\"campaigns\">"), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find(">plotted</a>"), std::string::npos);
  const std::size_t figure = dom.find("<figure id=\"ble-plot\">");
  ASSERT_NE(figure, std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("<svg", figure), std::string::npos);
  EXPECT_NE(dom.find("id=\"empirical\"", figure), std::string::npos);
  int bracket_rects = 0;
  for (std::size_t at = dom.find("class=\"bracket\""); at != std::string::npos;
       at = dom.find("class=\"bracket\"", at + 1))
    ++bracket_rects;
  EXPECT_EQ(bracket_rects, brackets);

  // The pixels: the empirical curve's blue and the failed runs' red are on screen.
  const std::string png = dir.file("page.png");
  const auto [shot_exit, shot_out] = run_command(browser + "--screenshot=" + png + " '" + url + "' 2>&1");
  ASSERT_EQ(shot_exit, 0) << shot_out;
  const std::optional<Image> image = read_png(png);
  ASSERT_TRUE(image.has_value()) << "cannot decode " << png;
  EXPECT_EQ(image->width, 1100);
  const int curve_blue = pixels_near(*image, 0x1f, 0x5f, 0xbf, 40);
  const int failed_red = pixels_near(*image, 0xd6, 0x27, 0x28, 40);
  std::printf("page screenshot: %d curve-blue and %d failed-red pixels\n", curve_blue, failed_red);
  EXPECT_GT(curve_blue, 200);  // a 2 px line across the plot
  EXPECT_GT(failed_red, 20);  // at least one failed run's dot
}

// Headless Chromium on the page's URL (skipped without /usr/bin/chromium): the DOM once its script
// has run, fetched from the API and written the page. Virtual time runs its 2 s refreshes at once.
std::string page_dom(const ScratchDir& dir, int port, const std::string& query) {
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/" + query;
  const auto [exit_code, dom] = run_command(
      "/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --no-first-run --user-data-dir=" +
      dir.file("profile") + " --virtual-time-budget=8000 --dump-dom '" + url + "' 2>/dev/null");
  EXPECT_EQ(exit_code, 0) << url;
  return dom;
}

int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The page a user works from (issue 16), driven by its own script in Chromium: while a campaign runs,
// the table per velocity and each velocity's steps, with a link to every stored run, come from
// GET /api/campaigns/{id}; the form and the Cancel button are wired to the API; the requests the page
// makes (same origin, JSON, the token) are answered as the page expects; after the cancel the page
// shows the new state. (Chromium's --dump-dom cannot click: the clicks' requests are made here.)
TEST(Server, PageScriptFollowsARunningCampaignAndItsRequestsWorkAsThePageSendsThem) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "no /usr/bin/chromium (Debian package chromium)";
  ScratchDir dir("page_live");
  const std::string db = dir.file("hvi.db");
  const std::string token = "page-token";
  // Many workers: each campaign gets cores / workers = 1 solver thread, so its velocities run one
  // after another (about 3 s each) and it is still running when the page is read, on any machine.
  ServeProcess server(db, dir.path() / "serve.log", {"--token", token, "--workers", "64"});
  const int port = server.port();
  // What the page's fetch sends on a write: its own origin, JSON, and the token from the form.
  const std::string origin = "http://127.0.0.1:" + std::to_string(port);
  const httplib::Headers page_headers = {{"Authorization", "Bearer " + token}, {"Origin", origin}};
  const httplib::Headers no_token = {{"Origin", origin}};
  const Reply submitted = post(port, "/api/campaigns", slow_campaign("watched").dump(), page_headers);
  ASSERT_EQ(submitted.status, 202) << submitted.body;
  const std::int64_t id = submitted.doc()["id"].get<std::int64_t>();
  const std::string path = "/api/campaigns/" + std::to_string(id);
  json before;
  const auto start = Clock::now();
  while (seconds_since(start) < 120) {
    before = get(port, path).doc();
    if (before["progress"].value("runs", 0) >= 1) break;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GE(before["progress"].value("runs", 0), 1) << before.dump(2);

  auto timed_dom = [&](const std::string& query) {
    const auto t0 = Clock::now();
    std::string dom = page_dom(dir, port, query);
    std::printf("chromium --dump-dom %s: %.2f s\n", query.c_str(), seconds_since(t0));
    return dom;
  };
  const std::string dom = timed_dom("?campaign=" + std::to_string(id));
  const json after = get(port, path).doc();
  ASSERT_EQ(after.value("state", ""), "running") << "the campaign must still run for this test";
  // The table the script wrote: one row per velocity of the document, each with its state.
  EXPECT_NE(dom.find("<table id=\"velocities\" data-live=\"running\">"), std::string::npos) << dom.substr(0, 3000);
  EXPECT_EQ(count_of(dom, "<tr class=\"velocity\""), static_cast<int>(before["velocities"].size()));
  for (const json& v : before["velocities"]) {
    std::ostringstream key;
    key << v["velocity_km_s"].get<double>();
    EXPECT_NE(dom.find("<tr class=\"velocity\" data-velocity=\"" + key.str() + "\""), std::string::npos) << key.str();
  }
  // Every step stored before the page loaded is listed with a link to its run, and nothing the API
  // did not have by the end.
  std::set<std::int64_t> runs_after;
  for (const json& v : after["velocities"])
    for (const json& step : v["steps"]) runs_after.insert(step["run_id"].get<std::int64_t>());
  int listed_before = 0;
  for (const json& v : before["velocities"])
    for (const json& step : v["steps"]) {
      const std::string run = std::to_string(step["run_id"].get<std::int64_t>());
      EXPECT_NE(dom.find("<a class=\"run-link\" href=\"/?run=" + run + "&amp;campaign=" + std::to_string(id) + "\">"),
                std::string::npos)
          << "run " << run;
      ++listed_before;
    }
  std::smatch m;
  std::string rest = dom;
  int links = 0;
  while (std::regex_search(rest, m, std::regex("class=\"run-link\" href=\"/\\?run=(\\d+)&amp;"))) {
    EXPECT_EQ(runs_after.count(std::stoll(m[1])), 1u) << "link to run " << m[1];
    ++links;
    rest = m.suffix();
  }
  EXPECT_GE(links, listed_before);
  // The form, the token field and the Cancel button, wired to the API.
  EXPECT_NE(dom.find("<form id=\"submit-form\" data-api=\"/api/campaigns\">"), std::string::npos);
  for (const char* input :
       {"f-shield", "f-scene", "f-velocities", "f-bracket", "f-tolerance", "f-mesh", "f-name", "f-token"})
    EXPECT_NE(dom.find(std::string("id=\"") + input + "\""), std::string::npos) << input;
  EXPECT_NE(dom.find("<option value=\"../scenes/whipple.json\">"), std::string::npos);
  EXPECT_NE(dom.find("<button id=\"cancel-button\" type=\"button\" data-api=\"" + path + "\">"), std::string::npos)
      << "a running campaign's Cancel button, shown";
  EXPECT_NE(dom.find("id=\"campaign-state\" class=\"state-running\">running<"), std::string::npos);

  // The form's document, as its script builds it from the fields: an error the server names the
  // field of (the page marks that input), and a good one accepted from the page's origin.
  const json from_form_bad = {{"shield", "../scenes/monolithic.json"},
                              {"velocities_km_s", {3, "fast"}},
                              {"diameter_bracket_mm", {1, 4}},
                              {"tolerance_mm", 1.0}};
  const Reply bad = post(port, "/api/campaigns", from_form_bad.dump(), page_headers);
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(bad.doc().value("field", ""), "velocities_km_s[1]");
  EXPECT_EQ(post(port, "/api/campaigns", from_form_bad.dump(), no_token).status, 401) << "no token typed";
  const json from_form = {{"name", "from-form"},    {"shield", "../scenes/monolithic.json"},
                          {"velocities_km_s", {3}}, {"diameter_bracket_mm", {1, 4}},
                          {"tolerance_mm", 1.0},    {"shield_mesh_mm", 1.0}};
  const Reply good = post(port, "/api/campaigns", from_form.dump(), page_headers);
  EXPECT_EQ(good.status, 202) << good.body;
  EXPECT_TRUE(good.doc()["id"].is_number_integer());
  EXPECT_EQ(del(port, "/api/campaigns/" + std::to_string(good.doc().value("id", 0LL)), page_headers).status / 100, 2);

  // The Cancel button's request, then the page again: cancelled, the button gone.
  EXPECT_EQ(del(port, path, no_token).status, 401) << "no token typed";
  const Reply cancel = del(port, path, page_headers);
  EXPECT_EQ(cancel.status, 202) << cancel.body;
  EXPECT_EQ(cancel.doc().value("state", ""), "cancelling");
  ASSERT_EQ(wait_for_state(port, path, {"cancelled"}, 60s).value("state", ""), "cancelled");
  const std::string cancelled = timed_dom("?campaign=" + std::to_string(id));
  EXPECT_NE(cancelled.find("<table id=\"velocities\" data-live=\"cancelled\">"), std::string::npos);
  EXPECT_NE(cancelled.find("id=\"campaign-state\" class=\"state-cancelled\">cancelled<"), std::string::npos);
  EXPECT_NE(cancelled.find("<button id=\"cancel-button\" type=\"button\" data-api=\"" + path + "\" hidden=\"\">"),
            std::string::npos);
}

// A campaign with a transition scan, over HTTP and on the page: the status carries the document's
// grid and per velocity the fit (the same as `hvi ble`'s), and the page's script adds the d50 column
// and lists the grid's runs with the steps.
TEST(Server, TransitionScanShowsInTheStatusAndOnThePage) {
  ScratchDir dir("page_scan");
  const std::string db = dir.file("hvi.db");
  ServeProcess server(db, dir.path() / "serve.log");
  const int port = server.port();
  json campaign = tiny_campaign("scanned");
  campaign["transition_scan"] = {{"points", 5}, {"half_width_pct", 30}};
  const Reply submitted = post(port, "/api/campaigns", campaign.dump());
  ASSERT_EQ(submitted.status, 202) << submitted.body;
  const std::int64_t id = submitted.doc().at("id").get<std::int64_t>();
  const std::string path = "/api/campaigns/" + std::to_string(id);
  const json status = wait_for_state(port, path, {"done", "error", "cancelled"}, 120s);
  ASSERT_EQ(status.value("state", ""), "done") << status.dump(2) << server.log();
  EXPECT_EQ(status["transition_scan"], json({{"points", 5}, {"half_width_pct", 30.0}}));
  const json curve = get(port, path + "/ble").doc();
  int scan_runs = 0;
  for (std::size_t i = 0; i < status["velocities"].size(); ++i) {
    const json& v = status["velocities"][i];
    ASSERT_TRUE(v["transition"].is_object()) << v.dump(2);
    EXPECT_EQ(v["transition"], curve["velocities"][i]["transition"]);
    EXPECT_TRUE(v["transition"]["complete"].get<bool>());
    scan_runs += static_cast<int>(v["transition"]["runs"].size());
  }
  EXPECT_GE(scan_runs, 6);  // 5 per velocity, fewer only where the bracket clamps the grid
  int steps = 0;
  for (const json& v : status["velocities"]) steps += static_cast<int>(v["steps"].size());
  EXPECT_EQ(status["progress"]["runs"], steps + scan_runs);  // the page's "N runs" counts the scan's

  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "no /usr/bin/chromium (Debian package chromium)";
  const std::string dom = page_dom(dir, port, "?campaign=" + std::to_string(id));
  EXPECT_NE(dom.find("<th>d50 mm (90%)</th>"), std::string::npos) << dom.substr(0, 3000);
  EXPECT_EQ(count_of(dom, "<td>scan</td>"), scan_runs);
  const json& fit = status["velocities"][0]["transition"]["fit"];
  if (fit["d50_mm"].is_number()) {
    char d50[32];
    std::snprintf(d50, sizeof d50, "<td>%.3f (", fit["d50_mm"].get<double>());
    EXPECT_NE(dom.find(d50), std::string::npos) << d50;
  }
}

// A run behind a bracket, opened from its step's link: the page's script draws its verdict, the
// evidence and the measurements from GET /api/stored-runs/{id}, and shows its section picture (the
// browser's request for it renders and keeps it).
TEST(Server, PageShowsAStoredRunsVerdictEvidenceMeasurementsAndPicture) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "no /usr/bin/chromium (Debian package chromium)";
  ScratchDir dir("page_run");
  const std::string db = dir.file("hvi.db");
  ServeProcess server(db, dir.path() / "serve.log");
  const int port = server.port();
  const Reply submitted = post(port, "/api/campaigns", tiny_campaign("opened").dump());
  ASSERT_EQ(submitted.status, 202);
  const std::int64_t id = submitted.doc()["id"].get<std::int64_t>();
  const json status = wait_for_state(port, "/api/campaigns/" + std::to_string(id), {"done", "error"}, 120s);
  ASSERT_EQ(status.value("state", ""), "done");
  json failed;  // a step that failed: its evidence says why
  for (const json& v : status["velocities"])
    for (const json& step : v["steps"])
      if (step["outcome"] == "perforation" || step["outcome"] == "spall") failed = step;
  ASSERT_TRUE(failed.is_object()) << status.dump(2);
  const std::string run_id = std::to_string(failed["run_id"].get<std::int64_t>());
  const json run = get(port, "/api/stored-runs/" + run_id).doc();

  const auto t0 = Clock::now();
  const std::string dom = page_dom(dir, port, "?run=" + run_id + "&campaign=" + std::to_string(id));
  std::printf("chromium --dump-dom of the run view: %.2f s\n", seconds_since(t0));
  EXPECT_NE(dom.find("<section id=\"run-view\" data-run=\"" + run_id + "\">"), std::string::npos);
  EXPECT_NE(dom.find("<a id=\"run-back\" href=\"/?campaign=" + std::to_string(id) + "\">"), std::string::npos);
  const std::string outcome = failed["outcome"];
  EXPECT_NE(dom.find("<p id=\"verdict\" class=\"verdict\">Verdict: <strong class=\"outcome-" + outcome + "\">" +
                     outcome + "</strong>"),
            std::string::npos)
      << dom.substr(0, 3000);
  const std::size_t evidence = dom.find("<table id=\"evidence\">");
  ASSERT_NE(evidence, std::string::npos);
  EXPECT_NE(dom.find("<td class=\"text\">" + run["evidence"]["criterion"].get<std::string>() + "</td>", evidence),
            std::string::npos);
  EXPECT_NE(dom.find("<th class=\"text\">time after impact us</th>", evidence), std::string::npos);
  const std::size_t measurements = dom.find("<table id=\"measurements\">");
  ASSERT_NE(measurements, std::string::npos);
  char hole[32];
  std::snprintf(hole, sizeof hole, "%.3f", run["measurements"]["hole_diameter_mm"].get<double>());
  EXPECT_NE(dom.find(std::string("<th class=\"text\">hole_diameter_mm</th><td class=\"text\">") + hole + "</td>",
                     measurements),
            std::string::npos);
  EXPECT_NE(dom.find("<img id=\"section-img\" src=\"/api/stored-runs/" + run_id + "/section.svg\""), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(db + ".pictures") / (run["input_hash"].get<std::string>() + ".svg")))
      << "the browser asked for the picture and the server kept it";
  // An unknown run: the page says so (404), the script draws nothing.
  EXPECT_EQ(get(port, "/?run=999999").status, 404);
}

TEST(RunStoreSchema, VersionOneFileIsMigratedToRunRequests) {
  ScratchDir dir("migrate");
  const std::string db = dir.file("v1.db");
  std::int64_t campaign = 0;
  {
    hvi::RunStore store(db);
    campaign = store.create_campaign("old", {{"name", "old"}});
  }
  {
    // What a v1 file is: the same tables without run_requests.
    hvi::Database raw(db, 5s);
    raw.exec_script("DROP TABLE run_requests; DROP INDEX work_queue_by_ref; PRAGMA user_version = 1;");
  }
  hvi::RunStore store(db);
  EXPECT_EQ(count_rows(db, "PRAGMA user_version"), hvi::RunStore::schema_version);
  EXPECT_EQ(store.get_campaign(campaign)->name, "old");
  const hvi::RunDefinition run = hvi::define_run(small_run(2.0));
  const hvi::RunSubmission submitted = store.submit_run_request(run.key, run.scene);
  EXPECT_EQ(submitted.request.state, hvi::CampaignState::queued);
  EXPECT_FALSE(submitted.existing);
  EXPECT_TRUE(store.submit_run_request(run.key, run.scene).existing);
  EXPECT_EQ(store.queue_counts().queued, 1);
}

}  // namespace
