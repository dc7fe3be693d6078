// What the Slurm executor reads in squeue's, sacct's and sbatch's own words, and the settings
// it takes: without a cluster (the integration test, slurm_executor_test.py, has one).
#include <gtest/gtest.h>

#include "daemon_config.hpp"
#include "scene/field_error.hpp"
#include "slurm/command_runner.hpp"
#include "slurm/slurm_states.hpp"

namespace granlab::daemon {
namespace {

TEST(SlurmStates, EveryStateMapsToWhatTheRunNeeds) {
  for (const char* s :
       {"PENDING", "RUNNING", "REQUEUED", "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUE_HOLD"})
    EXPECT_EQ(slurm_phase(s), SlurmPhase::active) << s;
  EXPECT_EQ(slurm_phase("COMPLETED"), SlurmPhase::completed);
  for (const char* s : {"TIMEOUT", "PREEMPTED", "NODE_FAIL", "BOOT_FAIL"})
    EXPECT_EQ(slurm_phase(s), SlurmPhase::stopped) << s;
  EXPECT_EQ(slurm_phase("CANCELLED by 0"), SlurmPhase::cancelled);
  for (const char* s : {"FAILED", "OUT_OF_MEMORY", "DEADLINE", "SOMETHING_NEW"})
    EXPECT_EQ(slurm_phase(s), SlurmPhase::failed) << s;
}

TEST(SlurmStates, SqueueLinesAreReadAndStepsIgnored) {
  const auto lines = parse_squeue(
      "17|granlab-aa|RUNNING|None\n18|granlab-bb|PENDING|Priority\n19_3|array|RUNNING|None\n\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].job_id, 17);
  EXPECT_EQ(lines[0].name, "granlab-aa");
  EXPECT_EQ(lines[1].state, "PENDING");
  EXPECT_EQ(lines[1].reason, "Priority");
}

TEST(SlurmStates, SacctLinesCarryExitCodeAndReason) {
  const auto lines = parse_sacct(
      "41|granlab-cc|TIMEOUT|0:15|None\n41.batch|batch|CANCELLED|0:15|\n"
      "42|granlab-cc|COMPLETED|0:0|None\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].exit_code, "0:15");
  EXPECT_EQ(lines[0].state, "TIMEOUT");
}

TEST(SlurmStates, AJobIsFoundByItsIdentityNotByAReusedId) {
  const auto lines = parse_sacct(
      "41|granlab-old|COMPLETED|0:0|None\n"
      "41|granlab-ours|PENDING|0:0|None\n"
      "43|granlab-ours|RUNNING|0:0|None\n");
  // Slurm reused id 41 for another job: ours is the one with our name.
  EXPECT_EQ(find_job(lines, "granlab-ours", 43)->state, "RUNNING");
  EXPECT_FALSE(find_job(lines, "granlab-ours", 44).has_value());
  // sbatch's answer lost with a previous process: the newest job of that name.
  EXPECT_EQ(find_job(lines, "granlab-ours", 0)->job_id, 43);
  EXPECT_FALSE(find_job(lines, "granlab-none", 0).has_value());
}

TEST(SlurmStates, SbatchParsableAnswer) {
  EXPECT_EQ(parse_sbatch_job_id("1234\n"), 1234);
  EXPECT_EQ(parse_sbatch_job_id("1234;cluster2\n"), 1234);
  EXPECT_FALSE(parse_sbatch_job_id("sbatch: error: invalid partition").has_value());
}

TEST(SlurmConfig, TheSlurmObjectIsReadStrictly) {
  DaemonConfig c;
  apply_config_json(c,
                    {{"executor", "slurm"},
                     {"slurm",
                      {{"partition", "short"},
                       {"time_limit", "2:00:00"},
                       {"sbatch_args", {"--qos=long"}},
                       {"parallel_runs", 64}}}},
                    "granlabd.json");
  EXPECT_EQ(c.executor, "slurm");
  EXPECT_EQ(c.slurm.partition, "short");
  EXPECT_EQ(c.slurm.sbatch_args, std::vector<std::string>{"--qos=long"});
  EXPECT_EQ(c.slurm.parallel_runs, 64);
  try {
    apply_config_json(c, {{"slurm", {{"partiton", "x"}}}}, "granlabd.json");
    FAIL() << "a misspelt field must be refused";
  } catch (const InvalidInput& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(e.errors()[0].path, "slurm.partiton");
  }
}

TEST(SlurmConfig, AnUnknownExecutorAndBadSlurmRangesAreRefusedByName) {
  DaemonConfig c;
  c.executor = "pbs";
  try {
    check_config(c);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors()[0].path, "executor");
    EXPECT_NE(e.errors()[0].allowed.find("slurm"), std::string::npos);
  }
  c.executor = "slurm";
  c.slurm.poll_seconds = 0;
  try {
    check_config(c);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors()[0].path, "slurm.poll_seconds");
  }
}

TEST(CommandRunner, CapturesOutputExitCodeAndTimeLimit) {
  const auto ok = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(ok.exit_code, 3);
  EXPECT_EQ(ok.out, "out\n");
  EXPECT_EQ(ok.err, "err\n");
  const auto slow = run_command({"sleep", "10"}, 0.2);
  EXPECT_TRUE(slow.timed_out);
  EXPECT_EQ(slow.exit_code, -1);
  const auto missing = run_command({"granlab-no-such-program"});
  EXPECT_EQ(missing.exit_code, -1);
  EXPECT_NE(missing.err.find("granlab-no-such-program"), std::string::npos);
}

}  // namespace
}  // namespace granlab::daemon
