// Campaigns: run i's draws come from (seed, i) alone; the table of a campaign run with
// two jobs equals, byte for byte, the merge of its four shards; a campaign killed with
// SIGKILL in the middle finishes on the rerun with no run missing or twice; and a bad
// campaign file names its line and field.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "homing/scenarios/campaign.hpp"
#include "test_dir.hpp"
#include "text_file.hpp"

namespace homing::scenarios {
namespace {

using testutil::Slurp;
// Eight short runs of the nominal approach (4 frames, no supersampling), the start error,
// light and noise drawn per run.
std::filesystem::path WriteCampaign(const testutil::TestDir& dir, const std::string& extra = "") {
  const auto file = dir / "campaign.yaml";
  std::ofstream(file) << "campaign: test\n"
                      << "scenario: " << HOMING_SOURCE_DIR << "/scenarios/rendezvous/nominal.yaml\n"
                      << "runs: 8\nseed: 5\n"
                      << "set: {max_frames: 4, render.supersampling: 1}\n"
                      << "vary:\n"
                      << "  - {field: initial_error.translation_pct, uniform: [0.0, 1.0]}\n"
                      << "  - {field: initial_error.seed, index: true}\n"
                      << "  - {field: \"lighting[0].sun_irradiance\", normal: [1.0, 0.1]}\n"
                      << "  - {field: render.read_noise_electrons, choice: [4, 8]}\n"
                      << "metrics: {tracked: tracked_frames, z_pct_max: error.z_pct.max}\n"
                      << "success: [{metric: z_pct_max, max: 0.5}]\n"
                      << extra;
  return file;
}

CampaignOptions Options(int jobs, int shard = 1, int shards = 1) {
  CampaignOptions o;
  o.jobs = jobs, o.threads_per_run = 1, o.shard = shard, o.shards = shards, o.quiet = true;
  o.homing_exe = HOMING_CLI;
  return o;
}

TEST(Campaign, DrawsDependOnTheIndexAlone) {
  testutil::TestDir dir("campaign_draws");
  const auto c = LoadCampaign(WriteCampaign(dir));
  ASSERT_TRUE(c) << c.error().ToString();
  const auto a = DrawRun(*c, 3), b = DrawRun(*c, 3), other = DrawRun(*c, 4);
  ASSERT_TRUE(a && b && other);
  EXPECT_EQ(a->scenario_yaml, b->scenario_yaml);
  EXPECT_NE(a->values[0].second, other->values[0].second);
  ASSERT_EQ(a->values.size(), 4u);
  EXPECT_EQ(a->values[1].second, "3");  // index: the run's index
  const double t = std::stod(a->values[0].second);
  EXPECT_GE(t, 0.0);
  EXPECT_LE(t, 1.0);
  EXPECT_NE(a->scenario_yaml.find("max_frames: 4"), std::string::npos);
  EXPECT_NE(a->scenario_yaml.find("seed: 8"), std::string::npos);  // the base's seed: campaign seed + index
}

TEST(Campaign, ShardsMergeToTheSameTableAsOneRun) {
  testutil::TestDir dir("campaign_shards");
  const auto c = LoadCampaign(WriteCampaign(dir));
  ASSERT_TRUE(c) << c.error().ToString();
  const auto whole = RunCampaign(*c, dir / "whole", Options(2));
  ASSERT_TRUE(whole) << whole.error().ToString();
  EXPECT_EQ(whole->finished, 8);
  std::vector<std::filesystem::path> shards;
  for (int k = 1; k <= 4; ++k) {
    shards.push_back(dir / ("shard" + std::to_string(k)));
    const auto r = RunCampaign(*c, shards.back(), Options(1, k, 4));
    ASSERT_TRUE(r) << r.error().ToString();
    EXPECT_EQ(r->finished, 2);
    EXPECT_TRUE(r->table.empty());  // a shard leaves the table to merge
  }
  const auto merged = MergeCampaign(shards, dir / "merged");
  ASSERT_TRUE(merged) << merged.error().ToString();
  const std::string table = Slurp(dir / "whole/results.csv");
  EXPECT_EQ(Slurp(*merged), table);
  EXPECT_EQ(Slurp(dir / "merged/summary.json"), Slurp(dir / "whole/summary.json"));
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 9);  // the header and 8 rows
  EXPECT_NE(Slurp(dir / "whole/report.md").find("8 of 8 runs finished"), std::string::npos);
  // Shards of another campaign do not merge in.
  const auto other = LoadCampaign(WriteCampaign(dir, "# edited\n"));
  ASSERT_TRUE(other);
  ASSERT_TRUE(RunCampaign(*other, dir / "other", Options(1, 1, 8)));
  shards.push_back(dir / "other");
  const auto mixed = MergeCampaign(shards, dir / "mixed");
  ASSERT_FALSE(mixed);
  EXPECT_EQ(mixed.error().where.field, "fingerprint");
}

int CountRows(const std::filesystem::path& dir) {
  int n = 0;
  std::error_code ec;
  if (!std::filesystem::exists(dir / "runs", ec)) return 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "runs", ec))
    n += std::filesystem::exists(e.path() / "row.json");
  return n;
}

TEST(Campaign, KilledInTheMiddleTheRerunFinishesWithEveryRunOnce) {
  testutil::TestDir dir("campaign_kill");
  const auto file = WriteCampaign(dir);
  const auto c = LoadCampaign(file);
  ASSERT_TRUE(c) << c.error().ToString();
  ASSERT_TRUE(RunCampaign(*c, dir / "reference", Options(2)));
  const std::string out = (dir / "killed").string(), cli = HOMING_CLI, f = file.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(cli.c_str(), cli.c_str(), "campaign", f.c_str(), "--out", out.c_str(), "--jobs", "2", "--threads-per-run",
            "1", "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (CountRows(dir / "killed") < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int done = CountRows(dir / "killed");
  ASSERT_GE(done, 3);
  ASSERT_LT(done, 8) << "the campaign finished before the kill: nothing was tested";
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(CountRows(dir / "killed"), done) << "a run outlived its campaign";
  const auto rerun = RunCampaign(*c, dir / "killed", Options(2));
  ASSERT_TRUE(rerun) << rerun.error().ToString();
  EXPECT_EQ(rerun->skipped, done);
  EXPECT_EQ(rerun->finished, 8 - done);
  EXPECT_EQ(Slurp(dir / "killed/results.csv"), Slurp(dir / "reference/results.csv"));
}

TEST(Campaign, FileErrorsNameTheirLineAndField) {
  testutil::TestDir dir("campaign_errors");
  struct Case {
    std::string text, field, message;
    int line;
  };
  const std::string head =
      std::string("campaign: t\nscenario: ") + HOMING_SOURCE_DIR + "/scenarios/rendezvous/nominal.yaml\n";
  const std::vector<Case> cases{
      {head + "runs: 2\nrns: 3\n", "rns", "unknown field", 4},
      {head + "runs: 0\n", "runs", "1..1000000", 3},
      {head + "runs: 2\nvary:\n  - {field: render.read_noise_electrons, uniform: [9, 1]}\n", "vary[0].uniform",
       "[low, high]", 5},
      {head + "runs: 2\nvary:\n  - {field: render.read_noise_electrons}\n", "vary[0].field", "exactly one of", 5},
      {head + "runs: 2\nvary:\n  - {field: initial_eror.seed, index: true}\n", "scenario", "initial_eror", 2},
      {head + "runs: 2\nset: {\"lighting[7].ambient\": 0.1}\n", "set.lighting[7].ambient", "no list item [7]", 4},
      {head + "runs: 2\nsuccess: [{metric: z}]\nmetrics: {y: a.b}\n", "success[0].metric", "not one of metrics", 4},
  };
  for (const Case& k : cases) {
    const auto file = dir / "bad.yaml";
    std::ofstream(file) << k.text;
    const auto c = LoadCampaign(file);
    ASSERT_FALSE(c) << k.text;
    EXPECT_EQ(c.error().field, k.field) << c.error().ToString();
    EXPECT_EQ(c.error().line, k.line) << c.error().ToString();
    EXPECT_NE(c.error().message.find(k.message), std::string::npos) << c.error().ToString();
  }
}

}  // namespace
}  // namespace homing::scenarios
