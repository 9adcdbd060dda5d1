// Conversions between RolloutChunk and SlotState (core/rollout_chunk.h, core/rollout_slot.h)
// and their DDS messages. Total in both directions: the receivers validate what they take
// (RolloutChunk::Validate, the actors' environments a slot state).
#pragma once

#include "core/rollout_chunk.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::RolloutChunk ToMessage(const RolloutChunk& chunk);
RolloutChunk FromMessage(const msg::RolloutChunk& message);
msg::SlotState ToMessage(const SlotState& state);
SlotState FromMessage(const msg::SlotState& message);

}  // namespace clrvis
