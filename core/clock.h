// Clock: where a library that keeps time (timeouts, liveness, wall seconds in its logs) reads
// it, so that the code that decides by time can be driven by a test. SteadyClock is the
// process's monotonic clock; ManualClock moves only when told. Thread-compatible.
#pragma once

#include <chrono>

namespace clrvis {

class Clock {
 public:
  virtual ~Clock() = default;
  // Seconds since an arbitrary, fixed origin; never goes back.
  virtual double Seconds() const = 0;
};

class SteadyClock : public Clock {
 public:
  double Seconds() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

class ManualClock : public Clock {
 public:
  double Seconds() const override { return now_; }
  void Advance(double seconds) { now_ += seconds; }

 private:
  double now_ = 1000.0;
};

}  // namespace clrvis
