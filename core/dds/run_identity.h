// Who a run's participants are, without DDS Security: `clrvis run` draws a run id (7 random
// bytes, kept in launch.json) and gives it to every node; a node's participant then has the GUID
// prefix  run id (7 bytes) | its role's code (1 byte) | 4 random bytes (new every start, so a
// restarted node is a new participant). A reader of a participant that has a run id takes a
// sample only from a writer of the same run whose role may publish the topic (core/dds/roles.h),
// and a NodeStatus only with the role its writer has: a stranger, another run's node, or a node
// of this run on a topic not its own is dropped and counted (Participant::foreign_samples()),
// so nobody else moves a version or round high-water mark.
//
// This tells the run's nodes from strangers and mistakes (another run's nodes, a tool left
// running, a misconfigured host), not from an attacker: GUID prefixes travel in cleartext and
// can be forged. Against attackers use DDS Security (core/dds/security.h), under which the
// authentication plugin chooses the prefixes and the permissions decide, and no run id is used.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "core/status.h"

namespace clrvis::dds {

using RunId = std::array<uint8_t, 7>;
using GuidPrefix = std::array<uint8_t, 12>;

// Lowercase hex digits of `n` bytes (a GUID prefix: 24).
std::string Hex(const uint8_t* bytes, size_t n);

// 14 lowercase hex digits of 7 bytes from getrandom(2).
StatusOr<std::string> NewRunId();
// A run id from its 14 hex digits; anything else is an error naming what was expected.
StatusOr<RunId> ParseRunId(const std::string& hex);

// The GUID prefix of a new participant of `role` (one of Roles()) in run `id`.
StatusOr<GuidPrefix> PrefixOf(const RunId& id, const std::string& role);
// The role of the participant with `prefix` if it is one of run `id`'s.
std::optional<std::string> RoleOf(const RunId& id, const GuidPrefix& prefix);

}  // namespace clrvis::dds
