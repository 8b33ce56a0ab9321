// The Slurm executor's pieces that need no cluster (issue 16): reading the scheduler's answers, and
// taking a job's result file — or refusing it when it is missing, partial, from another build or
// for another scene. The executor against a real one-node cluster: tests/slurm_campaign_test.sh.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "campaign_spec.hpp"
#include "run_or_reuse.hpp"
#include "serve_client.hpp"
#include "slurm_executor.hpp"
#include "solver_build.hpp"
#include "subprocess.hpp"

namespace hvi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using serve_test::ScratchDir;

TEST(SlurmAnswers, SacctLineGivesStateExitCodeSignalAndReason) {
  const auto done = parse_sacct_line("COMPLETED|0:0|None\n");
  ASSERT_TRUE(done);
  EXPECT_EQ(done->state, "COMPLETED");
  EXPECT_EQ(done->exit_code, 0);
  EXPECT_EQ(done->reason, "");
  const auto failed = parse_sacct_line("\nFAILED|3:0|NonZeroExitCode\n");
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->state, "FAILED");
  EXPECT_EQ(failed->exit_code, 3);
  EXPECT_EQ(failed->reason, "NonZeroExitCode");
  const auto cancelled = parse_sacct_line("CANCELLED by 0|0:15|None");
  ASSERT_TRUE(cancelled);
  EXPECT_EQ(cancelled->state, "CANCELLED");
  EXPECT_EQ(cancelled->signal, 15);
  EXPECT_FALSE(parse_sacct_line(""));
  EXPECT_FALSE(parse_sacct_line("\n\n"));
}

TEST(SlurmAnswers, ScontrolRecordGivesStateExitCodeAndReason) {
  const std::string record =
      "JobId=7 JobName=hvi-abc UserId=root(0) Priority=1 JobState=TIMEOUT Reason=TimeLimit "
      "Dependency=(null) Requeue=0 Restarts=0 ExitCode=0:15 RunTime=00:01:03";
  const auto s = parse_scontrol_job(record);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, "TIMEOUT");
  EXPECT_EQ(s->reason, "TimeLimit");
  EXPECT_EQ(s->exit_code, 0);
  EXPECT_EQ(s->signal, 15);
  const auto running = parse_scontrol_job("JobId=8 JobState=RUNNING Reason=None ExitCode=0:0");
  ASSERT_TRUE(running);
  EXPECT_TRUE(job_is_active(running->state));
  EXPECT_EQ(running->reason, "");
  EXPECT_FALSE(parse_scontrol_job("slurm_load_jobs error: Invalid job id specified"));
  EXPECT_TRUE(job_was_lost("NODE_FAIL"));
  EXPECT_FALSE(job_was_lost("TIMEOUT"));
  EXPECT_FALSE(job_is_active("COMPLETED"));
}

TEST(Subprocess, ReadsOutputExitStatusAndStopsAProgramPastItsTimeout) {
  const CommandOutput echo = run_program({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(echo.exit_code, 3);
  EXPECT_EQ(echo.out, "out\n");
  EXPECT_EQ(echo.err, "err\n");
  // Arguments reach the program as they are: no shell splits or expands them.
  const CommandOutput words = run_program({"printf", "%s|", "a b", "$HOME", "'q'"});
  EXPECT_EQ(words.out, "a b|$HOME|'q'|");
  EXPECT_EQ(run_program({"/no/such/program"}).exit_code, 127);
  const auto start = std::chrono::steady_clock::now();
  const CommandOutput slow = run_program({"sleep", "30"}, std::chrono::milliseconds(300));
  EXPECT_TRUE(slow.timed_out);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

// One campaign run done as a job would do it: the scene in the run's folder, `hvi run` on it with
// its build written beside (the job script's two commands), then taken or refused. The run is
// 4 mm at 6 km/s: at 2.5 mm this 1 mm mesh reaches a 4.8% energy error in its first 0.1 us of
// element contact, 0.2 pp under the guard, so any change to the debris after it tipped the run
// into error (the SPH shear limiter did: 5.4%), and the store needs a run that ends ok.
class JobResult : public ::testing::Test {
 protected:
  void SetUp() override {
    json doc = serve_test::tiny_campaign("job-result");
    const CampaignSpec spec = campaign_from_json(doc, "", "job-result");
    run_ = define_run(campaign_run_scene(spec, 6.0, 4.0));
    fs::create_directories(dir_.path() / "out");
    std::ofstream(dir_.path() / "scene.json") << run_.scene.dump(2);
    const std::string hvi = HVI_BINARY;
    const CommandOutput build = run_program({hvi, "version", "--solver-build"});
    ASSERT_EQ(build.exit_code, 0);
    std::ofstream(dir_.path() / "out" / "solver_build.txt") << build.out;
    const CommandOutput ran =
        run_program({hvi, "run", (dir_.path() / "scene.json").string(), "--out", (dir_.path() / "out").string()},
                    std::chrono::seconds(300));
    ASSERT_EQ(ran.exit_code, 0) << ran.err;
  }
  ScratchDir dir_{"job_result"};
  RunDefinition run_;
};

TEST_F(JobResult, IsStoredAsTheSameRunSimulatedHere) {
  RunStore job_store(dir_.file("job.db")), local_store(dir_.file("local.db"));
  const StoredRun taken = job_store.put_run(ingest_job_result(run_, dir_.path()));
  const StoredRun local = run_or_reuse(local_store, run_);
  EXPECT_EQ(taken.input_hash, local.input_hash);
  EXPECT_EQ(taken.input, local.input);
  EXPECT_EQ(taken.status, "ok");
  EXPECT_EQ(taken.status, local.status);
  EXPECT_FALSE(taken.outcome.empty());
  EXPECT_EQ(taken.outcome, local.outcome);
  EXPECT_EQ(taken.evidence, local.evidence);
  EXPECT_EQ(taken.measurements, local.measurements);
  EXPECT_EQ(taken.solver_version, local.solver_version);
  // The documents differ only in the clock.
  json a = taken.result, b = local.result;
  for (json* d : {&a, &b}) {
    d->erase("wall_s");
    d->erase("us_per_element_cycle");
  }
  EXPECT_EQ(a, b);
}

TEST_F(JobResult, MissingPartialForeignOrOtherBuildIsRefused) {
  const fs::path out = dir_.path() / "out";
  const auto refusal = [&] {
    try {
      ingest_job_result(run_, dir_.path());
    } catch (const ResultRefused& e) {
      return std::string(e.what());
    }
    return std::string("taken");
  };
  ASSERT_EQ(refusal(), "taken");
  const std::string summary = serve_test::read_text(out / "summary.json");

  std::ofstream(out / "summary.json") << summary.substr(0, summary.size() / 2);  // a job killed mid-write
  EXPECT_NE(refusal().find("partial"), std::string::npos) << refusal();
  std::ofstream(out / "summary.json") << R"({"status": "ok"})";  // JSON, but not a run's document
  EXPECT_NE(refusal().find("partial"), std::string::npos) << refusal();
  fs::remove(out / "summary.json");
  EXPECT_NE(refusal().find("missing"), std::string::npos) << refusal();
  std::ofstream(out / "summary.json") << summary;
  ASSERT_EQ(refusal(), "taken");

  // Another run's scene in this run's folder.
  json other = run_.scene;
  other["projectile"]["diameter_mm"] = 2.6;
  std::ofstream(out / "scene.json") << other.dump(2);
  EXPECT_NE(refusal().find("not the run it claims"), std::string::npos) << refusal();
  std::ofstream(out / "scene.json") << run_.scene.dump(2);
  ASSERT_EQ(refusal(), "taken");

  std::ofstream(out / "solver_build.txt") << "0.0.1+another\n";
  EXPECT_NE(refusal().find("solver build"), std::string::npos) << refusal();
}

}  // namespace
}  // namespace hvi
