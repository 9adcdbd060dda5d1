// Conversions between core/state_map.h's StateMap and its DDS message. Total in both
// directions: the receivers validate what they take.
#pragma once

#include "core/state_map.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::StateMap ToMessage(const StateMap& map);
StateMap FromMessage(const msg::StateMap& message);

}  // namespace clrvis
