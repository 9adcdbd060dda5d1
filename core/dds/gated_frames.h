// The label frames of a node that takes them from actors it was not dealing work to (the
// embedder, the labeler): through a FrameGate (core/frame_gate.h), each actor's frames under the
// certificate its id belongs to, the ids bound by the actors' statuses. Wiring only.
#pragma once

#include <functional>

#include "core/dds/take_loop.h"
#include "core/frame_gate.h"

namespace clrvis::dds {

// `on_frame` for each frame of `frames` the gate lets through, now or once its actor's status
// (one of `statuses`) came. The readers and the gate must outlive the loop.
inline Status AddGatedFrames(TakeLoop* loop, Reader<msg::LabelFrame>* frames,
                             Reader<msg::NodeStatus>* statuses, FrameGate<msg::LabelFrame>* gate,
                             std::function<void(const msg::LabelFrame&)> on_frame) {
  CLRVIS_RETURN_IF_ERROR(loop->AddWithWriter<msg::LabelFrame>(
      frames, [gate, on_frame](const msg::LabelFrame& f, const Participant::SampleWriter& w) {
        if (auto taken = gate->Offer(f.state_id(), f.actor_id(), w.identity, f)) on_frame(*taken);
      }));
  return loop->AddWithWriter<msg::NodeStatus>(
      statuses, [gate, on_frame](const msg::NodeStatus& s, const Participant::SampleWriter& w) {
        if (s.role() != "actor") return;
        for (const msg::LabelFrame& f : gate->Announce(s.node_id(), w.identity)) on_frame(f);
      });
}

}  // namespace clrvis::dds
