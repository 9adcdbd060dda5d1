// TakeLoop: a WaitSet loop that drains readers and hands each sample to its handler, on the
// thread that calls Run(). Stop() may be called from any thread (or a signal-watching thread)
// and wakes the loop through a GuardCondition. Handlers run one at a time, never on a Fast DDS
// listener thread, so they may touch the owner's state without locks.
#pragma once

#include <atomic>
#include <chrono>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <functional>
#include <memory>
#include <vector>

#include "core/dds/endpoint.h"

namespace clrvis::dds {

class TakeLoop {
 public:
  TakeLoop();
  ~TakeLoop();
  TakeLoop(const TakeLoop&) = delete;
  TakeLoop& operator=(const TakeLoop&) = delete;

  // Calls handler(sample) for every valid sample taken from `reader`. The reader must
  // outlive the loop.
  template <typename T>
  Status Add(Reader<T>* reader, std::function<void(const T&)> handler) {
    return AddTaker<T>(reader, [handler = std::move(handler)](
                                   const T& sample, const eprosima::fastdds::dds::SampleInfo&) {
      handler(sample);
    });
  }

  // The same, with who wrote each sample (Participant::WriterOf: under DDS Security, the
  // certificate of its writer), looked up for the readers that ask only.
  template <typename T>
  Status AddWithWriter(Reader<T>* reader,
                       std::function<void(const T&, const Participant::SampleWriter&)> handler) {
    return AddTaker<T>(reader,
                       [reader, handler = std::move(handler)](
                           const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
                         handler(sample, reader->participant()->WriterOf(info));
                       });
  }

  // Runs until Stop() (or until *stop_flag turns true, checked every tick: a signal handler
  // may set it), calling `on_idle` at least every `tick` (for timers and progress).
  // Returns OK after a stop, or the first error the WaitSet reports.
  Status Run(std::chrono::milliseconds tick = std::chrono::milliseconds(100),
             const std::function<void()>& on_idle = {},
             const std::atomic<bool>* stop_flag = nullptr);

  // Drains whatever is waiting now, without blocking; returns the number of samples handled.
  size_t Poll();
  // Waits up to `timeout` for a sample (or Stop()), then drains like Poll(). For owners that
  // interleave their own work with the loop (the actor steps environments between polls).
  StatusOr<size_t> WaitAndPoll(std::chrono::milliseconds timeout);

  void Stop();
  bool stopped() const { return stop_.load(); }

 private:
  struct Entry {
    eprosima::fastdds::dds::ReadCondition* condition = nullptr;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::function<size_t(size_t)> drain;
  };

  template <typename T>
  Status AddTaker(
      Reader<T>* reader,
      std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)> handler) {
    auto* condition = reader->raw()->create_readcondition(
        eprosima::fastdds::dds::NOT_READ_SAMPLE_STATE, eprosima::fastdds::dds::ANY_VIEW_STATE,
        eprosima::fastdds::dds::ANY_INSTANCE_STATE);
    if (condition == nullptr) {
      return Internal(std::string("cannot create a read condition on '") + TopicTraits<T>::kName +
                      "'");
    }
    auto sample = std::make_shared<T>();
    Entry entry;
    entry.condition = condition;
    entry.reader = reader->raw();
    entry.drain = [reader, sample, handler = std::move(handler)](size_t budget) {
      size_t taken = 0;
      eprosima::fastdds::dds::SampleInfo info;
      while (taken < budget && reader->TakeNext(sample.get(), &info)) {
        handler(*sample, info);
        ++taken;
      }
      return taken;
    };
    waitset_.attach_condition(*condition);
    entries_.push_back(std::move(entry));
    return Status::Ok();
  }

  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition wake_;
  std::vector<Entry> entries_;
  std::atomic<bool> stop_{false};
};

}  // namespace clrvis::dds
