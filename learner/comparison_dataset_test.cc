// The comparison dataset: persistence and reload, rejection of bad feedback with the file
// untouched, repeated feedback refused, torn or corrupt tails cut off, damage in the middle
// and failed writes stopping; the pair sampler's weighting over implied comparisons.
#include "learner/comparison_dataset.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>

#include "learner/pair_sampler.h"

namespace clrvis {
namespace {

std::string FreshPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  unlink(path.c_str());
  return path;
}

off_t FileSize(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? st.st_size : -1;
}

// states 0..9 with state i = (i, -i)
void AddTenStates(ComparisonDataset* d) {
  std::vector<uint64_t> ids;
  Eigen::MatrixXd s(2, 10);
  for (int i = 0; i < 10; ++i) {
    ids.push_back(static_cast<uint64_t>(i));
    s.col(i) << i, -i;
  }
  ASSERT_TRUE(d->AddStates(ids, s).ok());
}

ClusterRanking Ranking(uint32_t round, std::vector<std::vector<uint64_t>> clusters) {
  ClusterRanking r;
  r.round = round;
  r.labeler_id = "sim-0";
  r.labeler_kind = "simulated";
  r.clusters = std::move(clusters);
  r.human_seconds = 30;
  return r;
}

TEST(ComparisonDatasetTest, PersistsAndReloads) {
  const std::string path = FreshPath("reload");
  {
    auto d = std::move(ComparisonDataset::Open(path, 2)).value();
    AddTenStates(d.get());
    ASSERT_TRUE(d->AddRanking(Ranking(0, {{0, 1}, {2, 3, 4}, {5}})).ok());
    ComparisonSet c;
    c.round = 0;
    c.labeler_id = "drlhp-0";
    c.pairs = {{7, 8, 0.f}, {9, 6, 1.f}};
    c.human_seconds = 6;
    ASSERT_TRUE(d->AddComparisons(c).ok());
  }
  auto d = std::move(ComparisonDataset::Open(path, 2)).value();
  EXPECT_EQ(d->num_states(), 10u);
  EXPECT_EQ(d->State(7)[0], 7.0);
  EXPECT_EQ(d->State(7)[1], -7.0);
  ASSERT_EQ(d->rankings().size(), 1u);
  EXPECT_EQ(d->rankings()[0].clusters[1], (std::vector<uint64_t>{2, 3, 4}));
  EXPECT_EQ(d->rankings()[0].labeler_kind, "simulated");
  EXPECT_EQ(d->num_pairs(), 2u);
  EXPECT_DOUBLE_EQ(d->human_seconds(), 36.0);
  EXPECT_EQ(d->recovered_tail_bytes(), 0u);
}

// each bad ranking is refused with its reason, and the file does not change by a byte
TEST(ComparisonDatasetTest, BadRankingsAreRejectedAndChangeNothing) {
  const std::string path = FreshPath("bad");
  auto d = std::move(ComparisonDataset::Open(path, 2)).value();
  AddTenStates(d.get());
  const off_t size = FileSize(path);
  struct Case {
    ClusterRanking ranking;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {Ranking(0, {{0, 1}, {2, 99}}), "unknown state 99"},
      {Ranking(0, {{0, 1}, {2, 1}}), "state 1 is in cluster 1 and in cluster 2"},
      {Ranking(0, {{0, 0}, {2}}), "state 0 is in cluster 1 twice"},
      {Ranking(0, {{0, 1, 2}}), "at least two"},
      {Ranking(0, {}), "at least two"},
      {Ranking(0, {{0}, {}}), "cluster 2 is empty"},
  };
  for (const Case& c : cases) {
    const Status s = d->AddRanking(c.ranking);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << c.reason;
    EXPECT_NE(s.message().find(c.reason), std::string::npos) << s.message();
  }
  ClusterRanking negative = Ranking(0, {{0}, {1}});
  negative.human_seconds = -1;
  EXPECT_FALSE(d->AddRanking(negative).ok());
  EXPECT_EQ(FileSize(path), size);
  EXPECT_TRUE(d->rankings().empty());
  // a state re-sent with another vector is refused too
  Eigen::MatrixXd other(2, 1);
  other << 5, 5;
  EXPECT_FALSE(d->AddStates({3}, other).ok());
  EXPECT_EQ(FileSize(path), size);
}

TEST(ComparisonDatasetTest, RepeatedFeedbackIsNotAppliedTwice) {
  auto d = std::move(ComparisonDataset::Open(FreshPath("repeat"), 2)).value();
  AddTenStates(d.get());
  ASSERT_TRUE(d->AddRanking(Ranking(3, {{0}, {1}})).ok());
  EXPECT_EQ(d->AddRanking(Ranking(3, {{2}, {4}})).code(), StatusCode::kAlreadyExists);
  EXPECT_TRUE(d->AddRanking(Ranking(4, {{2}, {4}})).ok());
  EXPECT_EQ(d->rankings().size(), 2u);
  AddTenStates(d.get());  // the same states again: no-op
  EXPECT_EQ(d->num_states(), 10u);
}

TEST(ComparisonDatasetTest, TornOrCorruptTailIsCutOff) {
  const std::string path = FreshPath("torn");
  {
    auto d = std::move(ComparisonDataset::Open(path, 2)).value();
    AddTenStates(d.get());
    ASSERT_TRUE(d->AddRanking(Ranking(0, {{0}, {1}})).ok());
  }
  const off_t whole = FileSize(path);
  // a torn append: half a record of garbage at the end
  std::ofstream(path, std::ios::app | std::ios::binary) << std::string("CRD1\x02\x00\x00\x00", 8);
  {
    auto d = std::move(ComparisonDataset::Open(path, 2)).value();
    EXPECT_EQ(d->rankings().size(), 1u);
    EXPECT_EQ(d->recovered_tail_bytes(), 8u);
    EXPECT_EQ(FileSize(path), whole);
    ASSERT_TRUE(d->AddRanking(Ranking(1, {{2}, {3}})).ok());  // appends cleanly after the cut
  }
  // flip a byte inside the last record: its CRC fails, it is dropped, the first survives
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(FileSize(path) - 6);
    f.put('\x7f');
  }
  auto d = std::move(ComparisonDataset::Open(path, 2)).value();
  ASSERT_EQ(d->rankings().size(), 1u);
  EXPECT_EQ(d->rankings()[0].round, 0u);
  EXPECT_EQ(d->num_states(), 10u);
}

// Damage in the middle (a flipped byte in the first ranking, with a whole ranking after it) is
// not a torn write: Open refuses with the offset and the records after it, cuts nothing, and
// copies the bytes from the damage on aside.
TEST(ComparisonDatasetTest, DamageInTheMiddleStopsAndKeepsEverything) {
  const std::string path = FreshPath("middle");
  off_t first_ranking = 0;
  {
    auto d = std::move(ComparisonDataset::Open(path, 2)).value();
    AddTenStates(d.get());
    first_ranking = FileSize(path);
    ASSERT_TRUE(d->AddRanking(Ranking(0, {{0}, {1}})).ok());
    ASSERT_TRUE(d->AddRanking(Ranking(1, {{2}, {3}})).ok());
  }
  const off_t whole = FileSize(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(first_ranking + 20);
    f.put('\x7f');
  }
  const auto reopened = ComparisonDataset::Open(path, 2);
  ASSERT_FALSE(reopened.ok());
  EXPECT_EQ(reopened.status().code(), StatusCode::kDataLoss);
  const std::string& m = reopened.status().message();
  EXPECT_NE(m.find("offset " + std::to_string(first_ranking)), std::string::npos) << m;
  EXPECT_NE(m.find("1 whole record(s) follow"), std::string::npos) << m;
  EXPECT_EQ(FileSize(path), whole);  // nothing cut
  const std::string aside = path + ".from-" + std::to_string(first_ranking);
  EXPECT_EQ(FileSize(aside), whole - first_ranking);
  unlink(aside.c_str());
}

// A write that fails (here: the file-size limit, as a full disk would) is an IoError, and every
// later append fails too: the file may end in a part of a record, and nothing goes after it.
TEST(ComparisonDatasetTest, AFailedWriteFailsEveryLaterAppend) {
  const std::string path = FreshPath("full");
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);  // write() returns EFBIG instead
    auto d = std::move(ComparisonDataset::Open(path, 2)).value();
    AddTenStates(d.get());
    struct rlimit limit = {static_cast<rlim_t>(FileSize(path) + 10),
                           static_cast<rlim_t>(FileSize(path) + 10)};
    setrlimit(RLIMIT_FSIZE, &limit);
    const Status first = d->AddRanking(Ranking(0, {{0}, {1}}));
    if (first.code() != StatusCode::kIoError) _exit(1);
    limit = {RLIM_INFINITY, RLIM_INFINITY};
    setrlimit(RLIMIT_FSIZE, &limit);  // room again: still refused
    const Status second = d->AddRanking(Ranking(1, {{2}, {3}}));
    if (second.code() != StatusCode::kIoError ||
        second.message().find("can no longer be written") == std::string::npos) {
      _exit(2);
    }
    if (d->rankings().size() != 0) _exit(3);
    _exit(0);
  }
  int status = -1;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // reopened: the torn part is cut, the states are there, no ranking was acknowledged
  auto d = std::move(ComparisonDataset::Open(path, 2)).value();
  EXPECT_EQ(d->num_states(), 10u);
  EXPECT_TRUE(d->rankings().empty());
  EXPECT_EQ(d->recovered_tail_bytes(), 10u);
}

// clusters of sizes 1, 2, 3 imply 2 + 3 + 6 = 11 comparisons; each is equally likely
TEST(PairSamplerTest, EveryImpliedComparisonIsEquallyLikely) {
  auto d = std::move(ComparisonDataset::Open("", 2)).value();
  AddTenStates(d.get());
  ASSERT_TRUE(d->AddRanking(Ranking(0, {{0}, {1, 2}, {3, 4, 5}})).ok());
  EXPECT_EQ(d->rankings()[0].NumImpliedComparisons(), 11);
  PairSampler sampler(d.get());
  EXPECT_EQ(sampler.total_weight(), 11.0);
  std::mt19937_64 rng(1);
  PairBatch batch;
  ASSERT_TRUE(sampler.Sample(110000, &rng, &batch).ok());
  std::map<std::pair<int, int>, int> counts;
  for (Eigen::Index k = 0; k < batch.first.cols(); ++k) {
    const int a = static_cast<int>(batch.first(0, k)), b = static_cast<int>(batch.second(0, k));
    EXPECT_EQ(batch.preference(k), 1.f);
    auto cluster = [](int id) { return id == 0 ? 0 : (id <= 2 ? 1 : 2); };
    ASSERT_GT(cluster(a), cluster(b));  // the first state is always from the better cluster
    ++counts[{a, b}];
  }
  EXPECT_EQ(counts.size(), 11u);
  for (const auto& [pair, n] : counts) EXPECT_NEAR(n / 110000.0, 1.0 / 11, 0.004);
}

}  // namespace
}  // namespace clrvis
