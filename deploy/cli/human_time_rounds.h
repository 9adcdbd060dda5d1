// What `clrvis human-time` (deploy/cli/cmd_human_time.cc) works from: its arguments and the
// rounds of the captures it is given, each round's map with its states' frames.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "labeler/human_server.h"
#include "labeler/human_time_model.h"
#include "labeler/simulated_human.h"

namespace clrvis::cli {

struct HumanTimeArgs {
  std::vector<std::string> captures;
  std::string config, out;
  std::vector<int> ranked_clusters;  // empty: the config's
  int inspect = 2;
  std::vector<int> rounds;  // empty: every round
  KlmConstants klm;
  std::string node = CLRVIS_NODE;
  std::string driver = std::string(CLRVIS_SOURCE_DIR) + "/labeler/web/tools/human_time_driver.mjs";
  // --compare: DRLHP's comparisons instead, `pairs` of each round, by the comparison page's
  // scripted person
  bool compare = false;
  int pairs = 20;
  std::string compare_driver =
      std::string(CLRVIS_SOURCE_DIR) + "/labeler/web/tools/compare_time_driver.mjs";
  std::string chromium = "/usr/bin/chromium";
  bool keep = false;
};

struct CapturedRound {
  uint32_t round = 0;
  std::vector<MapPoint> points;
  std::vector<HumanMapState> states;
};

// What the page's server hands over on its HTTP threads (a ranking, a comparison's answer), for
// the command's thread to take once `count` came or `timeout` passed, whichever first.
template <typename T>
class PageBox {
 public:
  Status Put(const T& item) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.push_back(item);
    cv_.notify_all();
    return Status::Ok();
  }
  std::vector<T> TakeAtLeast(size_t count, std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return items_.size() >= count; });
    return std::exchange(items_, {});
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> items_;
};

// The rounds of a capture whose map's every state has its frame, in round order.
StatusOr<std::vector<CapturedRound>> ReadRounds(const std::string& path);

// `clrvis human-time --compare`: the modelled seconds of DRLHP's comparisons
// (deploy/cli/human_time_compare.cc).
int RunComparisonTime(const HumanTimeArgs& args,
                      const std::vector<std::vector<CapturedRound>>& captures);

}  // namespace clrvis::cli
