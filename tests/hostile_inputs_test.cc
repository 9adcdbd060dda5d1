// Crafted files, each a few hundred bytes that once made a command allocate gigabytes or run
// for minutes, fed to the clrvis commands that read them: each is a clear error (exit 2, one
// line naming the file) at a peak RSS within 64 MB of `clrvis --help`'s. And the in-process
// parsers the nodes use on what arrives from the network (PNG frames).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "core/image.h"
#include "core/mcap/mcap.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using testing::ReadFile;

struct Outcome {
  int code = -1;
  long peak_rss_kb = 0;
  std::string err;
};

// `clrvis ARGS...` as a direct child (no shell between, so wait4 reports its own peak RSS)
Outcome Clrvis(const std::vector<std::string>& args, const std::string& err_path) {
  const std::string program = testing::BuiltProgram("deploy/clrvis");
  std::vector<std::string> argv = {program};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(null, 1);
    dup2(err, 2);
    execv(program.c_str(), raw.data());
    _exit(127);
  }
  Outcome o;
  int status = 0;
  struct rusage usage;
  for (int waited_ms = 0; pid > 0; waited_ms += 20) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) {
      o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      o.peak_rss_kb = usage.ru_maxrss;
      break;
    }
    if (done < 0 || waited_ms > 120000) {  // a command that hangs on broken input: a finding
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      o.code = -2;
      break;
    }
    usleep(20000);
  }
  o.err = ReadFile(err_path);
  return o;
}

class HostileInputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    baseline_ = Clrvis({"--help"}, err_);
    ASSERT_EQ(baseline_.code, 0);
    ASSERT_GT(baseline_.peak_rss_kb, 0);
  }
  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = dir_ + name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  // a clear error: exit 2, one line on stderr that holds `what`, memory near the baseline's
  void ExpectRefused(const std::vector<std::string>& args, const std::string& what) {
    const Outcome o = Clrvis(args, err_);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(what), std::string::npos) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_LT(o.peak_rss_kb, baseline_.peak_rss_kb + 64 * 1024)
        << "peak RSS " << o.peak_rss_kb << " kB, `clrvis --help` " << baseline_.peak_rss_kb;
  }

  std::string dir_ = ::testing::TempDir() + "/hostile_" + std::to_string(getpid()) + "_";
  std::string err_ = dir_ + "err";
  Outcome baseline_;
};

// "a billion laughs": eleven levels of aliases, each nine of the level below
std::string AliasBomb() {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'k'; ++c) {
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int k = 0; k < 9; ++k) bomb += std::string(k ? ", *" : "*") + static_cast<char>(c - 1);
    bomb += "]\n";
  }
  return bomb;
}

// a real zstd capture whose first chunk then declares `declared` uncompressed bytes
std::string CaptureDeclaring(const std::string& path, uint64_t declared) {
  {
    auto w = std::move(mcap::McapWriter::Open(path)).value();
    const uint16_t s = *w->AddSchema("clrvis::msg::StateMap", "omgidl", "struct StateMap {};");
    const uint16_t c = *w->AddChannel("clrvis/StateMap", s, "cdr");
    for (uint32_t k = 0; k < 20; ++k)
      EXPECT_TRUE(w->Write({c, k, k, k, std::string(100, 'x')}).ok());
    EXPECT_TRUE(w->Close().ok());
  }
  std::string bytes = ReadFile(path);
  // magic (8), the Header record (opcode, u64 length, body), then the Chunk record: opcode,
  // u64 length, start and end time (2 x u64), then the uncompressed size
  uint64_t header_length = 0;
  std::memcpy(&header_length, bytes.data() + 9, 8);
  const size_t chunk = 8 + 9 + header_length;
  EXPECT_EQ(bytes[chunk], 0x06);
  std::memcpy(bytes.data() + chunk + 9 + 16, &declared, 8);
  return bytes;
}

TEST_F(HostileInputsTest, ACaptureChunkDeclaringGigabytesCostsWhatItHolds) {
  // under the 64 MiB limit: streamed, so the declaration allocates nothing
  const std::string under = Write("under.mcap", CaptureDeclaring(dir_ + "u.mcap", 60u << 20));
  ExpectRefused({"capture", "info", "--verify", under}, "does not decompress to its declared size");
  // over it: refused on the declaration
  const std::string over = Write("over.mcap", CaptureDeclaring(dir_ + "o.mcap", 1ull << 30));
  ExpectRefused({"capture", "info", "--verify", over}, "more than the limit");
}

TEST_F(HostileInputsTest, ANpyHeaderAskingFor16GiBIsCheckedAgainstTheFile) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (67108864, 32), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string npy("\x93NUMPY\x01\x00", 8);
  npy += static_cast<char>(header.size() & 0xff);
  npy += static_cast<char>(header.size() >> 8);
  npy += header + std::string(64, '\0');
  const std::string path = Write("big.npy", npy);
  ExpectRefused({"tsne", path, dir_ + "map.csv", "--quiet"}, "data shorter than shape");
}

TEST_F(HostileInputsTest, BrokenYamlIsALineNotAnExceptionOrAnHour) {
  // a non-scalar key (once an uncaught yaml-cpp exception)
  const std::string key = Write("key.yaml", "env:\n  name: reacher\n? [a, b]\n: 1\n");
  ExpectRefused({"config", "check", key}, key + ":3: a key that is not a plain value");
  // an alias bomb (a 506-byte one walked for 29 s)
  const std::string bomb = AliasBomb();
  const std::string aliases = Write("bomb.yaml", bomb);
  ExpectRefused({"config", "check", aliases}, aliases + ":1: an anchor");
  // a lone comma, on which yaml-cpp's parser reports documents for ever (the YAML fuzzer's
  // first finding: `config check` never ended): an answer, at once
  const std::string comma = Write("comma.yaml", "env:\n  name: reacher\n,\n");
  const Outcome o = Clrvis({"config", "check", comma}, err_);
  EXPECT_EQ(o.code, 2) << o.err;
}

// Every command that reads a run config, on every kind of broken YAML: exit 2 and one line
// naming the file, never an uncaught exception (which aborts, exit 134) or a hang.
TEST_F(HostileInputsTest, EveryConfigReadingCommandAnswersBrokenYamlWithOneLine) {
  const std::string bomb = AliasBomb();
  const std::vector<std::pair<std::string, std::string>> corpus = {
      {"key", "env:\n  name: reacher\n? [a, b]\n: 1\n"},
      {"bomb", bomb},
      {"syntax", "env: [1, 2\n"},
      {"binary", std::string("\0\xff\xfe\x01env\0", 9)},
      {"list", "- 1\n- 2\n"},
      {"deep", std::string(5000, '[')},
      {"types", "env: {name: [1, 2]}\n"},
      {"twice", "env:\n  name: reacher\nenv:\n  name: swimmer\n"},
      {"tab", "env:\n\tname: reacher\n"},
  };
  for (const auto& [name, text] : corpus) {
    const std::string config = Write(name + ".yaml", text);
    const std::string out = dir_ + name + "_out";
    const std::vector<std::vector<std::string>> commands = {
        {"config", "check", config},
        {"run", config, "--out", out + "_run"},
        {"experiment", config, "--out", out + "_exp"},
        {"learner", "--config", config, "--run-dir", out + "_learner"},
        {"actor", "--config", config},
        {"embedder", "--config", config},
        {"labeler", "--config", config},
        {"oracle", "--env", "reacher", "--config", config, "--out", out + "_oracle"},
        {"record", "--config", config, "--out", out + ".mcap"},
    };
    for (const auto& args : commands) {
      SCOPED_TRACE(name + ".yaml: clrvis " + args[0]);
      const Outcome o = Clrvis(args, err_);
      EXPECT_EQ(o.code, 2) << o.err;
      EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
      EXPECT_NE(o.err.find(config), std::string::npos) << o.err;
    }
  }
}

// What a LabelFrame carries is decoded only after its header's size is checked: a PNG header
// of 32768 x 32768 (3 GiB of pixels to OpenCV) is refused without decoding
TEST(HostilePngTest, APngHeaderIsCheckedBeforeDecoding) {
  Image small{4, 3, std::vector<uint8_t>(36, 200)};
  std::vector<uint8_t> png = EncodePng(small).value();
  ASSERT_EQ(PngDimensions(png).value(), std::make_pair(4, 3));
  EXPECT_TRUE(DecodePng(png).ok());
  EXPECT_FALSE(DecodePng(png, 3).ok());  // wider than allowed
  struct rusage before;
  getrusage(RUSAGE_SELF, &before);
  png[16] = 0;
  png[17] = 0;
  png[18] = 0x80;
  png[19] = 0;  // width 32768
  png[20] = 0;
  png[21] = 0;
  png[22] = 0x80;
  png[23] = 0;  // height 32768
  const auto decoded = DecodePng(png);
  ASSERT_FALSE(decoded.ok());
  EXPECT_NE(decoded.status().message().find("32768x32768"), std::string::npos)
      << decoded.status().ToString();
  struct rusage after;
  getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 64 * 1024);
  // not a PNG at all (OpenCV would try every format it knows)
  EXPECT_FALSE(
      DecodePng({'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}).ok());
}

}  // namespace
}  // namespace clrvis
