#include "tests/support/netns.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace clrvis::testing {
namespace {

int Sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

}  // namespace

std::optional<TestNetwork> TestNetwork::Create(const std::vector<std::string>& names,
                                               const std::string& tag, std::string* error) {
  if (geteuid() != 0) {
    *error = "network namespaces need root";
    return std::nullopt;
  }
  const int pid = static_cast<int>(getpid());
  TestNetwork net(names, tag, "10.4" + std::to_string(pid % 10) + "." + std::to_string(pid % 250));
  const std::string sw = net.Switch();
  // what a test killed before its clean-up left under the same names goes first
  for (const std::string& h : names) Sh("ip netns del " + net.Ns(h));
  Sh("ip netns del " + sw);
  std::string setup = "ip netns add " + sw + " && ip -n " + sw +
                      " link add br0 type bridge && ip -n " + sw + " link set br0 up";
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string& h = names[k];
    const std::string ns = net.Ns(h), dev = net.Device(h), peer = dev + "s";
    setup += " && ip netns add " + ns + " && ip link add " + dev + " type veth peer name " + peer +
             " && ip link set " + dev + " netns " + ns + " && ip link set " + peer + " netns " +
             sw + " && ip -n " + sw + " link set " + peer + " master br0 && ip -n " + sw +
             " link set " + peer + " up && ip -n " + ns + " addr add " + net.Address(h) +
             "/24 dev " + dev + " && ip -n " + ns + " link set " + dev + " up && ip -n " + ns +
             " link set lo up";
  }
  if (Sh(setup) != 0) {
    *error = "could not make the test network: " + setup;
    return std::nullopt;  // the destructor of `net` deletes what was made
  }
  return std::optional<TestNetwork>(std::move(net));
}

TestNetwork::TestNetwork(TestNetwork&& other) noexcept
    : names_(std::move(other.names_)),
      tag_(std::move(other.tag_)),
      subnet_(std::move(other.subnet_)),
      loss_rules_(std::move(other.loss_rules_)),
      owned_(other.owned_) {
  other.owned_ = false;
}

TestNetwork::~TestNetwork() {
  if (!owned_) return;
  for (const std::string& h : names_) Sh("ip netns del " + Ns(h));
  Sh("ip netns del " + Switch());
}

int TestNetwork::IndexOf(const std::string& host) const {
  for (size_t k = 0; k < names_.size(); ++k) {
    if (names_[k] == host) return static_cast<int>(k);
  }
  return -1;
}

std::string TestNetwork::Address(const std::string& host) const {
  return subnet_ + "." + std::to_string(IndexOf(host) + 1);
}

std::string TestNetwork::On(const std::string& host) const { return "ip netns exec " + Ns(host); }

bool TestNetwork::Rule(const std::string& host, const std::string& rule, bool on) const {
  bool ok = true;
  for (const char* chain : {"INPUT", "OUTPUT"}) {
    // "%s" in a rule is the chain's own side of an interface: -i into a host, -o out of it
    std::string r = rule;
    const size_t at = r.find("%s");
    if (at != std::string::npos) r.replace(at, 2, std::string(chain) == "INPUT" ? "-i" : "-o");
    const std::string args = std::string(chain) + " " + r;
    if (on) {
      ok &= Sh(On(host) + " iptables -A " + args) == 0;
    } else {
      while (Sh(On(host) + " iptables -C " + args) == 0) Sh(On(host) + " iptables -D " + args);
    }
  }
  return ok;
}

bool TestNetwork::Loss(const std::string& host, double p) {
  // one loss rule at a time on a host: the last one asked for
  const auto old = loss_rules_.find(host);
  if (old != loss_rules_.end()) {
    Rule(host, old->second, false);
    loss_rules_.erase(old);
  }
  if (p <= 0) return true;
  char rule[128];
  std::snprintf(rule, sizeof(rule), "-m statistic --mode random --probability %.4f -j DROP", p);
  loss_rules_[host] = rule;
  return Rule(host, rule, true);
}

bool TestNetwork::Partition(const std::string& host, bool on) {
  // every packet but the host's own loopback
  return Rule(host, "! %s lo -j DROP", on) || !on;
}

bool TestNetwork::Slow(const std::string& host, int kbit) {
  const std::string dev = Device(host);
  Sh(On(host) + " tc qdisc del dev " + dev + " root");
  if (kbit <= 0) return true;
  return Sh(On(host) + " tc qdisc add dev " + dev + " root tbf rate " + std::to_string(kbit) +
            "kbit burst 32kbit latency 400ms") == 0;
}

std::optional<ChildProcess> TestNetwork::Start(const std::string& host, const std::string& command,
                                               const std::string& log, bool private_shm) const {
  ChildOptions o;
  const std::string run = "exec " + On(host) + " " + command + " >> " + log + " 2>&1";
  o.argv = private_shm ? std::vector<std::string>{"/usr/bin/unshare", "-m", "/bin/sh", "-c",
                                                  "mount -t tmpfs tmpfs /dev/shm && " + run}
                       : std::vector<std::string>{"/bin/sh", "-c", run};
  auto p = ChildProcess::Start(o);
  if (!p.ok()) return std::nullopt;
  return std::move(*p);
}

}  // namespace clrvis::testing
