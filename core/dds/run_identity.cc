#include "core/dds/run_identity.h"

#include <sys/random.h>

#include <cstdio>

#include "core/dds/roles.h"

namespace clrvis::dds {

namespace {

Status Random(uint8_t* out, size_t n) {
  size_t got = 0;
  while (got < n) {
    const ssize_t r = ::getrandom(out + got, n - got, 0);
    if (r < 0) return Internal("getrandom failed");
    got += static_cast<size_t>(r);
  }
  return Status::Ok();
}

// a role's code: its place in Roles(), from 1 (0 is no role)
int CodeOf(const std::string& role) {
  const auto& roles = Roles();
  for (size_t k = 0; k < roles.size(); ++k) {
    if (roles[k].role == role) return static_cast<int>(k) + 1;
  }
  return 0;
}

}  // namespace

std::string Hex(const uint8_t* bytes, size_t n) {
  std::string hex;
  char byte[3];
  for (size_t k = 0; k < n; ++k) {
    std::snprintf(byte, sizeof(byte), "%02x", bytes[k]);
    hex += byte;
  }
  return hex;
}

StatusOr<std::string> NewRunId() {
  RunId id;
  CLRVIS_RETURN_IF_ERROR(Random(id.data(), id.size()));
  return Hex(id.data(), id.size());
}

StatusOr<RunId> ParseRunId(const std::string& hex) {
  RunId id;
  if (hex.size() != 2 * id.size()) {
    return InvalidArgument("a run id is 14 hex digits, got '" + hex + "'");
  }
  for (size_t k = 0; k < id.size(); ++k) {
    unsigned value = 0;
    for (int d = 0; d < 2; ++d) {
      const char c = hex[2 * k + static_cast<size_t>(d)];
      const int digit = c >= '0' && c <= '9'   ? c - '0'
                        : c >= 'a' && c <= 'f' ? c - 'a' + 10
                        : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                               : -1;
      if (digit < 0) return InvalidArgument("a run id is 14 hex digits, got '" + hex + "'");
      value = value * 16 + static_cast<unsigned>(digit);
    }
    id[k] = static_cast<uint8_t>(value);
  }
  return id;
}

StatusOr<GuidPrefix> PrefixOf(const RunId& id, const std::string& role) {
  const int code = CodeOf(role);
  if (code == 0) {
    return InvalidArgument("'" + role + "' is not a role of a run (one of " + RoleNames() + ")");
  }
  GuidPrefix prefix{};
  std::copy(id.begin(), id.end(), prefix.begin());
  prefix[7] = static_cast<uint8_t>(code);
  CLRVIS_RETURN_IF_ERROR(Random(prefix.data() + 8, 4));
  return prefix;
}

std::optional<std::string> RoleOf(const RunId& id, const GuidPrefix& prefix) {
  if (!std::equal(id.begin(), id.end(), prefix.begin())) return std::nullopt;
  const int code = prefix[7];
  const auto& roles = Roles();
  if (code < 1 || code > static_cast<int>(roles.size())) return std::nullopt;
  return roles[static_cast<size_t>(code) - 1].role;
}

}  // namespace clrvis::dds
