// TestNetwork: the project's own test hosts on one machine: a network namespace per host, all
// joined by veth pairs to one bridge in a switch namespace of their own (nothing of the
// machine's own network is touched), on a private /24. Faults are put on a host's link with
// the kernel's tools (netem is not in this machine's kernel): iptables drops packets at random
// (`-m statistic --mode random`) or all of them (a partition), tc's token bucket (tbf) makes a
// slow link. Every command runs as root (CI does; tests skip without it). The destructor
// deletes the namespaces, with whatever rules they held. Not thread-safe.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/child_process.h"

namespace clrvis::testing {

class TestNetwork {
 public:
  // Hosts `names` (short: each is part of a namespace and device name), or nullopt with the
  // reason in *error. `tag` keeps concurrent tests' namespaces apart.
  static std::optional<TestNetwork> Create(const std::vector<std::string>& names,
                                           const std::string& tag, std::string* error);
  TestNetwork(TestNetwork&& other) noexcept;
  TestNetwork& operator=(TestNetwork&&) = delete;
  ~TestNetwork();

  // host k's address ("10.41.7.2")
  std::string Address(const std::string& host) const;
  // "ip netns exec NS": the prefix of a command run on `host`
  std::string On(const std::string& host) const;

  // Drops each packet into and out of `host` with probability `p` (0: the rule goes).
  bool Loss(const std::string& host, double p);
  // Drops every packet into and out of `host` (true), or none again (false).
  bool Partition(const std::string& host, bool on);
  // Limits `host`'s link to `kbit` kilobits per second both ways (0: no limit).
  bool Slow(const std::string& host, int kbit);

  // `command` on `host`, its output appended to `log`; with a private /dev/shm (so shared
  // memory carries nothing between hosts) unless `private_shm` is false (one host's processes
  // then share the machine's, as `clrvis status` on that host must).
  std::optional<ChildProcess> Start(const std::string& host, const std::string& command,
                                    const std::string& log, bool private_shm = true) const;

 private:
  TestNetwork(std::vector<std::string> names, std::string tag, std::string subnet)
      : names_(std::move(names)), tag_(std::move(tag)), subnet_(std::move(subnet)) {}
  int IndexOf(const std::string& host) const;
  std::string Ns(const std::string& host) const { return "cl" + tag_ + host; }
  std::string Switch() const { return "cl" + tag_ + "sw"; }
  std::string Device(const std::string& host) const { return "c" + tag_ + host; }
  bool Rule(const std::string& host, const std::string& chain_rule, bool on) const;

  std::vector<std::string> names_;
  std::string tag_, subnet_;
  std::map<std::string, std::string> loss_rules_;  // the random-drop rule on each host
  bool owned_ = true;
};

}  // namespace clrvis::testing
