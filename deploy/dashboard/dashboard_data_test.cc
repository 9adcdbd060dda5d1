// The dashboard's JSON from a run folder's files, without a run or a server: long curves
// thinned with their last point kept, nan as null, the latest map, the oracle run's final
// return, and no oracle reward on the map when a person labels.
#include "deploy/dashboard/dashboard_data.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

namespace clrvis::cli {
namespace {

TEST(DashboardDataTest, BuildsTheStateFromTheRunsFiles) {
  const std::string run = ::testing::TempDir() + "/dashboard_data_" + std::to_string(getpid());
  std::system(("rm -rf " + run + " && mkdir -p " + run + "/maps " + run + "/oracle").c_str());
  {
    std::ofstream curve(run + "/curve.csv");
    curve << "update,env_steps,round,episodes,oracle_return\n";
    for (int u = 1; u <= 5001; ++u) curve << u << "," << u * 2048 << ",0,2," << -u << "\n";
    std::ofstream(run + "/metrics.csv")
        << "round,human_seconds,env_steps,oracle_return,agreement,heldout_agreement\n"
        << "0,45.0,10240,-9.5,0.81,nan\n1,90.0,20480,-4.25,0.86,0.84\n";
    std::ofstream(run + "/maps/round_000.csv") << "state_id,x,y,oracle_reward\n1,0,0,-1\n";
    std::ofstream(run + "/maps/round_002.csv")
        << "state_id,x,y,oracle_reward,learned_reward\n1,0.5,1.5,-2,0.25\n2,1,2,-3,nan\n";
    std::ofstream oracle(run + "/oracle/curve.csv");
    oracle << "update,env_steps,round,episodes,oracle_return\n";
    for (int u = 1; u <= 20; ++u) oracle << u << "," << u * 2048 << ",0,2," << u << "\n";
  }
  NodeTable nodes;
  NodeReport learner;
  learner.role = "learner";
  learner.node_id = "learner";
  nodes.Add("aa", "vm", learner, NodeTable::Clock::now());
  DashboardSources sources{run, "reacher", "simulated", 8, run + "/oracle"};
  nlohmann::json j = nlohmann::json::parse(DashboardJson(sources, nodes, NodeTable::Clock::now()));

  EXPECT_EQ(j["run"]["env"], "reacher");
  const auto& steps = j["curve"]["env_steps"];
  EXPECT_LE(steps.size(), kMaxPoints + 1);
  EXPECT_GT(steps.size(), kMaxPoints / 2);
  EXPECT_EQ(steps.front(), 2048);
  EXPECT_EQ(steps.back(), 5001 * 2048);  // the last update is always there
  EXPECT_EQ(j["curve"]["oracle_return"].back(), -5001);
  EXPECT_EQ(j["rounds"]["env_steps"], nlohmann::json({10240, 20480}));
  EXPECT_TRUE(j["rounds"]["heldout_agreement"][0].is_null());  // nan
  EXPECT_EQ(j["rounds"]["heldout_agreement"][1], 0.84);
  EXPECT_EQ(j["oracle"]["env_steps"].size(), 20u);
  EXPECT_DOUBLE_EQ(j["oracle"]["final_return"].get<double>(), 15.5);  // mean of 11..20
  EXPECT_EQ(j["map"]["round"], 2);
  EXPECT_EQ(j["map"]["x"], nlohmann::json({0.5, 1}));
  EXPECT_EQ(j["map"]["oracle_reward"], nlohmann::json({-2, -3}));
  EXPECT_EQ(j["map"]["learned_reward"][0], 0.25);
  EXPECT_TRUE(j["map"]["learned_reward"][1].is_null());
  ASSERT_EQ(j["nodes"].size(), 1u);
  EXPECT_EQ(j["nodes"][0]["host"], "vm");

  // a person labels: the map carries no oracle reward; no oracle run: none
  sources.labeler = "human";
  sources.oracle_dir.clear();
  j = nlohmann::json::parse(DashboardJson(sources, nodes, NodeTable::Clock::now()));
  EXPECT_EQ(j["map"]["oracle_reward"], nlohmann::json({nullptr, nullptr}));
  EXPECT_EQ(j["map"]["learned_reward"][0], 0.25);
  EXPECT_TRUE(j["oracle"].is_null());
  // a folder without files: empty arrays, no map
  sources.run_dir = run + "/nothing";
  j = nlohmann::json::parse(DashboardJson(sources, nodes, NodeTable::Clock::now()));
  EXPECT_TRUE(j["curve"]["env_steps"].empty());
  EXPECT_TRUE(j["map"].is_null());
  std::system(("rm -rf " + run).c_str());
}

}  // namespace
}  // namespace clrvis::cli
