#include "core/build_info.h"

#include <cstdio>
#include <fstream>
#include <vector>

#include "core/crc32.h"

// CLRVIS_BUILD_COMMIT, written at every build (core/build_commit.cmake); the fuzzers compile this
// file without it (tests/fuzz/CMakeLists.txt)
#if __has_include("build_commit.h")
#include "build_commit.h"
#endif
#ifndef CLRVIS_BUILD_COMMIT
#define CLRVIS_BUILD_COMMIT "unknown"
#endif
#ifndef CLRVIS_BUILD_FLAGS
#define CLRVIS_BUILD_FLAGS "unknown"
#endif
#ifndef CLRVIS_VERSION
#define CLRVIS_VERSION "unknown"
#endif

namespace clrvis {
namespace {

std::string CompiledIsa() {
  std::string isa;
  auto add = [&isa](bool on, const char* name) {
    if (on) isa += std::string(isa.empty() ? "" : " ") + name;
  };
#ifdef __SSE4_2__
  add(true, "sse4.2");
#endif
#ifdef __AVX__
  add(true, "avx");
#endif
#ifdef __AVX2__
  add(true, "avx2");
#endif
#ifdef __FMA__
  add(true, "fma");
#endif
#ifdef __AVX512F__
  add(true, "avx512f");
#endif
#ifdef __AVX512DQ__
  add(true, "avx512dq");
#endif
#ifdef __AVX512BW__
  add(true, "avx512bw");
#endif
#ifdef __AVX512VL__
  add(true, "avx512vl");
#endif
#ifdef __ARM_NEON
  add(true, "neon");
#endif
  return isa.empty() ? "baseline" : isa;
}

std::string CpuIsa() {
  std::string isa;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  auto add = [&isa](bool on, const char* name) {
    if (on) isa += std::string(isa.empty() ? "" : " ") + name;
  };
  add(__builtin_cpu_supports("sse4.2"), "sse4.2");
  add(__builtin_cpu_supports("avx"), "avx");
  add(__builtin_cpu_supports("avx2"), "avx2");
  add(__builtin_cpu_supports("fma"), "fma");
  add(__builtin_cpu_supports("avx512f"), "avx512f");
  add(__builtin_cpu_supports("avx512dq"), "avx512dq");
  add(__builtin_cpu_supports("avx512bw"), "avx512bw");
  add(__builtin_cpu_supports("avx512vl"), "avx512vl");
#endif
  return isa.empty() ? "baseline" : isa;
}

std::string BinaryCrc() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  if (!in) return "unknown";
  std::vector<char> buffer(1 << 20);
  uint32_t crc = 0;
  while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0) {
    crc = Crc32(buffer.data(), static_cast<size_t>(in.gcount()), crc);
  }
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08x", crc);
  return hex;
}

}  // namespace

std::string BuildInfo::Flavour() const {
  return compiler + "; " + flags + "; compiled for " + isa + "; CPU with " + cpu;
}

BuildInfo ThisBuild() {
  BuildInfo b;
  b.version = CLRVIS_VERSION;
  b.commit = CLRVIS_BUILD_COMMIT;
#if defined(__clang__)
  b.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  b.compiler = std::string("gcc ") + __VERSION__;
#else
  b.compiler = "unknown";
#endif
  b.flags = CLRVIS_BUILD_FLAGS;
  b.isa = CompiledIsa();
  b.cpu = CpuIsa();
  b.binary = BinaryCrc();
  return b;
}

}  // namespace clrvis
