#include "core/dds/take_loop.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {
// samples taken from one reader before the others get a turn, so a flood on one topic
// cannot starve the rest
constexpr size_t kFairnessBudget = 64;
}  // namespace

TakeLoop::TakeLoop() { waitset_.attach_condition(wake_); }

TakeLoop::~TakeLoop() {
  waitset_.detach_condition(wake_);
  for (auto& entry : entries_) {
    waitset_.detach_condition(*entry.condition);
    entry.reader->delete_readcondition(entry.condition);
  }
}

size_t TakeLoop::Poll() {
  size_t total = 0;
  for (;;) {
    size_t round = 0;
    for (auto& entry : entries_) round += entry.drain(kFairnessBudget);
    total += round;
    if (round == 0 || stop_.load()) return total;
  }
}

StatusOr<size_t> TakeLoop::WaitAndPoll(std::chrono::milliseconds timeout) {
  fdds::ConditionSeq active;
  const ReturnCode_t rc = waitset_.wait(active, internal::ToDuration(timeout));
  if (rc != ReturnCode_t::RETCODE_OK && rc != ReturnCode_t::RETCODE_TIMEOUT) {
    return Internal("DDS WaitSet wait failed with code " + std::to_string(rc()));
  }
  return Poll();
}

Status TakeLoop::Run(std::chrono::milliseconds tick, const std::function<void()>& on_idle,
                     const std::atomic<bool>* stop_flag) {
  while (!stop_.load()) {
    if (stop_flag != nullptr && stop_flag->load()) break;
    CLRVIS_RETURN_IF_ERROR(WaitAndPoll(tick).status());
    if (on_idle) on_idle();
  }
  return Status::Ok();
}

void TakeLoop::Stop() {
  stop_.store(true);
  wake_.set_trigger_value(true);
}

}  // namespace clrvis::dds
