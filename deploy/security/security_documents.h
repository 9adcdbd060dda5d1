// The XML documents of DDS Security's builtin access control (OMG DDS Security 1.1, 9.4), as
// `clrvis security init` writes them before signing (deploy/security/keystore.h):
// - governance: every domain 0..232, no unauthenticated participant, join access control,
//   discovery and liveliness encrypted (RTPS messages as a whole not protected: each of their
//   submessages is); every topic with read and write access control, its submessages signed
//   and its data encrypted;
// - permissions of one identity: the topics core/dds/roles.h grants its role, in the
//   partitions given (its standing ones, dds::StandingPartitionsOf, or one run's), on every
//   domain, for the validity given; everything else denied.
#pragma once

#include <string>

#include "core/dds/roles.h"

namespace clrvis::cli {

std::string GovernanceXml();

// `subject`: the identity certificate's subject in RFC 2253 form ("CN=actor,O=CLRVis ...");
// `not_before`/`not_after`: "YYYY-MM-DDTHH:MM:SS" (UTC); `partitions`: names or fnmatch
// patterns ("capture-*"), at least one.
std::string PermissionsXml(const dds::RoleTopics& role, const std::string& subject,
                           const std::string& not_before, const std::string& not_after,
                           const std::vector<std::string>& partitions);

}  // namespace clrvis::cli
