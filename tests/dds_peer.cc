// dds_peer: the other process of the DDS round-trip tests.
//
//   (every mode takes the DDS partition to use as its last argument)
//   dds_peer echo FROM_DOMAIN TO_DOMAIN     every sample of every project topic read on
//                                           FROM_DOMAIN is written again on TO_DOMAIN; exits 0
//                                           once one of each type went through, 1 on timeout
//   dds_peer latest DOMAIN                  prints the version of every PolicyWeights sample
//                                           it gets until 3 s after the first (30 s at most),
//                                           one per line
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "core/dds/endpoint.h"
#include "core/dds/take_loop.h"

namespace clrvis {
namespace {

using dds::Participant;
using dds::ParticipantOptions;

std::string partition;

std::unique_ptr<Participant> MakeParticipant(int domain, const std::string& name) {
  ParticipantOptions options;
  options.domain_id = domain;
  options.partition = partition;
  options.name = name;
  auto p = Participant::Create(options);
  if (!p.ok()) {
    std::cerr << "dds_peer: " << p.status().ToString() << "\n";
    std::exit(1);
  }
  return std::move(p).value();
}

template <typename T>
struct Relay {
  std::unique_ptr<dds::Reader<T>> reader;
  std::unique_ptr<dds::Writer<T>> writer;
};

template <typename T>
Status AddRelay(Participant* from, Participant* to, dds::TakeLoop* loop, Relay<T>* relay,
                std::set<std::string>* seen) {
  CLRVIS_ASSIGN_OR_RETURN(relay->writer, dds::Writer<T>::Create(to));
  CLRVIS_ASSIGN_OR_RETURN(relay->reader, dds::Reader<T>::Create(from));
  auto* writer = relay->writer.get();
  return loop->Add<T>(relay->reader.get(), [writer, seen](const T& sample) {
    Status s = writer->Write(sample);
    if (!s.ok()) std::cerr << "dds_peer: " << s.ToString() << "\n";
    seen->insert(dds::TopicTraits<T>::kName);
  });
}

// of a reliable topic: every echoed sample acknowledged (best-effort status has none)
template <typename T>
void WaitForAcknowledgments(Relay<T>* relay) {
  if (dds::TopicTraits<T>::kKind == dds::TopicKind::kStatus) return;
  Status s = relay->writer->WaitForAcknowledgments(std::chrono::seconds(10));
  if (!s.ok()) std::cerr << "dds_peer: " << s.ToString() << "\n";
}

int Echo(int from_domain, int to_domain) {
  auto from = MakeParticipant(from_domain, "dds_peer-from");
  auto to = MakeParticipant(to_domain, "dds_peer-to");
  dds::TakeLoop loop;
  std::set<std::string> seen;
  dds::PerMessageType<Relay> relays;  // one of every message type
  Status added;
  std::apply(
      [&](auto&... relay) {
        ((added = added.ok() ? AddRelay(from.get(), to.get(), &loop, &relay, &seen) : added), ...);
      },
      relays);
  if (!added.ok()) {
    std::cerr << "dds_peer: " << added.ToString() << "\n";
    return 1;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  Status run = loop.Run(std::chrono::milliseconds(20), [&] {
    if (seen.size() == dds::kMessageTypes || std::chrono::steady_clock::now() > deadline) {
      loop.Stop();
    }
  });
  if (!run.ok() || seen.size() != dds::kMessageTypes) {
    std::cerr << "dds_peer: relayed " << seen.size() << " of " << dds::kMessageTypes << " types\n";
    return 1;
  }
  // reliable topics: let every echoed sample be acknowledged before tearing down
  std::apply([](auto&... relay) { (WaitForAcknowledgments(&relay), ...); }, relays);
  // the best-effort NodeStatus may be needed again if the test missed it: linger briefly
  loop.Stop();
  return 0;
}

int Latest(int domain) {
  auto participant = MakeParticipant(domain, "dds_peer-latest");
  auto reader = dds::Reader<msg::PolicyWeights>::Create(participant.get());
  if (!reader.ok()) {
    std::cerr << "dds_peer: " << reader.status().ToString() << "\n";
    return 1;
  }
  // the first sample may take a while on a loaded machine (discovery, then the durable
  // history); whatever else comes within 3 s after it is printed too
  msg::PolicyWeights weights;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  bool first = true;
  while (std::chrono::steady_clock::now() < deadline) {
    if ((*reader)->TakeWithin(std::chrono::milliseconds(100), &weights).ok()) {
      std::cout << weights.version() << " " << weights.params().size() << std::endl;
      if (first) deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
      first = false;
    }
  }
  return 0;
}

}  // namespace
}  // namespace clrvis

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "echo" && argc == 5) {
    clrvis::partition = argv[4];
    return clrvis::Echo(std::atoi(argv[2]), std::atoi(argv[3]));
  }
  if (mode == "latest" && argc == 4) {
    clrvis::partition = argv[3];
    return clrvis::Latest(std::atoi(argv[2]));
  }
  std::cerr << "usage: dds_peer echo FROM_DOMAIN TO_DOMAIN PARTITION | "
               "dds_peer latest DOMAIN PARTITION\n";
  return 2;
}
