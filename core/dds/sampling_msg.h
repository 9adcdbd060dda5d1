// Conversions between the sampling values of core/sampling.h and their DDS messages. Total in
// both directions: the receivers validate what they take.
#pragma once

#include "core/sampling.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::SampleRequest ToMessage(const SampleRequest& request);
SampleRequest FromMessage(const msg::SampleRequest& message);
msg::LabelFrame ToMessage(const LabelFrame& frame);
LabelFrame FromMessage(const msg::LabelFrame& message);

}  // namespace clrvis
