// A process that dies of a fatal signal names it and prints its stack on stderr, then dies of
// that same signal (its exit status, and a core dump where the system keeps them, unchanged).
#include "core/crash_report.h"

#include <gtest/gtest.h>

#include <csignal>

namespace clrvis {
namespace {

[[gnu::noinline]] void Crash(volatile int* p) { *p = 1; }

class CrashReportDeathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "the sanitizer reports fatal signals itself";
#endif
  }
};

TEST_F(CrashReportDeathTest, ASegmentationFaultPrintsItsSignalAndStackAndStillKillsTheProcess) {
  EXPECT_EXIT(
      {
        InstallCrashReport();
        InstallCrashReport();  // idempotent
        Crash(nullptr);
      },
      ::testing::KilledBySignal(SIGSEGV),
      "clrvis: fatal signal 11 \\(SEGV\\) at address 0x0, pid [0-9]+; stack "
      "\\(addr2line[^\n]*\n.*(core_test|libclrvis)");
}

TEST_F(CrashReportDeathTest, AnAbortIsReportedToo) {
  EXPECT_EXIT(
      {
        InstallCrashReport();
        std::abort();
      },
      ::testing::KilledBySignal(SIGABRT), "clrvis: fatal signal 6 \\(ABRT\\)");
}

}  // namespace
}  // namespace clrvis
