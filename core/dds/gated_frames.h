// The label frames of a node that takes them from actors it was not dealing work to (the
// embedder, the labeler): through a FrameGate (core/frame_gate.h), each actor's frames of the
// slots the learner dealt it and under the certificate the learner holds its id bound to, both
// read from the learner's requests. Wiring only.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/dds/take_loop.h"
#include "core/frame_gate.h"

namespace clrvis::dds {

// `on_frame` for each frame of `frames` the gate lets through, now or once the request that
// dealt its slot (one of `requests`) came; `on_request` (if given) for each request, before the
// frames it lets through. The readers and the gate must outlive the loop.
inline Status AddGatedFrames(TakeLoop* loop, Reader<msg::LabelFrame>* frames,
                             Reader<msg::SampleRequest>* requests, FrameGate<msg::LabelFrame>* gate,
                             std::function<void(const msg::LabelFrame&)> on_frame,
                             std::function<void(const msg::SampleRequest&)> on_request = nullptr) {
  CLRVIS_RETURN_IF_ERROR(loop->AddWithWriter<msg::LabelFrame>(
      frames, [gate, on_frame](const msg::LabelFrame& f, const Participant::SampleWriter& w) {
        if (auto taken = gate->Offer(f.state_id(), f.actor_id(), w.identity, f)) on_frame(*taken);
      }));
  return loop->Add<msg::SampleRequest>(
      requests, [gate, on_frame, on_request](const msg::SampleRequest& r) {
        if (on_request) on_request(r);
        std::vector<SampleWork> work;
        for (const msg::SampleWork& w : r.work()) {
          work.push_back({w.slot(), w.actor_id(), w.identity()});
        }
        for (const msg::LabelFrame& f : gate->Deal(r.round(), work)) on_frame(f);
      });
}

}  // namespace clrvis::dds
