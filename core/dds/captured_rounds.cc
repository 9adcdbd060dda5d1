#include "core/dds/captured_rounds.h"

#include <utility>

#include "core/dds/capture_topics.h"
#include "core/mcap/mcap.h"

namespace clrvis::dds {
namespace {

template <typename T>
bool Is(const std::string& topic) {
  return topic == TopicTraits<T>::kName;
}

}  // namespace

StatusOr<CapturedRun> ReadCapturedRun(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(auto reader, mcap::McapReader::Open(path));
  CapturedRun run;
  Status error;
  const auto& channels = reader->channels();
  const auto keep = [&](auto decoded, auto&& use) {
    if (!decoded.ok()) {
      error = decoded.status();
      return false;
    }
    use(std::move(decoded).value());
    return true;
  };
  const auto round_of = [&run](uint32_t round) -> CapturedRound& {
    CapturedRound& r = run.rounds[round];
    r.round = round;
    return r;
  };
  CLRVIS_RETURN_IF_ERROR(reader->ReadMessages([&](const mcap::Message& m) {
    const auto channel = channels.find(m.channel_id);
    if (channel == channels.end()) return true;
    const std::string& topic = channel->second.topic;
    if (Is<msg::LabelFrame>(topic)) {
      return keep(DecodeCaptured<msg::LabelFrame>(m.data), [&](msg::LabelFrame f) {
        round_of(f.round()).frames.emplace(f.state_id(), std::move(f));  // the first copy
      });
    }
    if (Is<msg::StateMap>(topic)) {
      return keep(DecodeCaptured<msg::StateMap>(m.data), [&](msg::StateMap s) {
        const uint32_t round = s.round();
        round_of(round).map = std::move(s);
      });
    }
    if (Is<msg::SampleRequest>(topic)) {
      return keep(DecodeCaptured<msg::SampleRequest>(m.data), [&](msg::SampleRequest r) {
        const uint32_t round = r.round();
        round_of(round).request = std::move(r);
      });
    }
    if (Is<msg::RewardModelWeights>(topic)) {
      return keep(DecodeCaptured<msg::RewardModelWeights>(m.data), [&](msg::RewardModelWeights w) {
        const uint64_t version = w.version();
        run.reward_models.emplace(version, std::move(w));
      });
    }
    return true;
  }));
  if (!error.ok()) return Status(error.code(), path + ": " + error.message());
  return run;
}

}  // namespace clrvis::dds
