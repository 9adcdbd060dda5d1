// Conversions between RolloutChunk (core/rollout_chunk.h) and its DDS message. Total in both
// directions: the learner validates what it takes (RolloutChunk::Validate).
#pragma once

#include "core/rollout_chunk.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::RolloutChunk ToMessage(const RolloutChunk& chunk);
RolloutChunk FromMessage(const msg::RolloutChunk& message);

}  // namespace clrvis
