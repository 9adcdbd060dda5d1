#include "deploy/security/security_documents.h"

namespace clrvis::cli {

namespace {

constexpr char kHeader[] = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
constexpr char kDomains[] = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

// XML text of a value we wrote ourselves: topic names, role names and certificate subjects,
// escaped all the same
std::string Escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Criteria(const char* tag, const std::vector<std::string>& topics,
                     const std::vector<std::string>& partitions) {
  if (topics.empty()) return "";
  std::string out = std::string("        <") + tag + ">\n          <topics>\n";
  for (const std::string& t : topics) out += "            <topic>" + Escaped(t) + "</topic>\n";
  out += "          </topics>\n          <partitions>";
  for (const std::string& p : partitions) out += "<partition>" + Escaped(p) + "</partition>";
  out += "</partitions>\n";
  out += std::string("        </") + tag + ">\n";
  return out;
}

}  // namespace

std::string GovernanceXml() {
  return std::string(kHeader) +
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " +
         kDomains +
         "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         // not the whole RTPS message: every submessage of every topic and of discovery is signed
         // or encrypted already (below), and Debian's Fast DDS 2.9.1 aborts on an assertion
         // when it signs a message whose readers all left (SecurityManager::encode_rtps_message,
         // seen in a secure learner's teardown)
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>SIGN</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string PermissionsXml(const dds::RoleTopics& role, const std::string& subject,
                           const std::string& not_before, const std::string& not_after,
                           const std::vector<std::string>& partitions) {
  return std::string(kHeader) +
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
         "  <permissions>\n"
         "    <grant name=\"clrvis-" +
         Escaped(role.role) +
         "\">\n"
         "      <subject_name>" +
         Escaped(subject) +
         "</subject_name>\n"
         "      <validity><not_before>" +
         not_before + "</not_before><not_after>" + not_after +
         "</not_after></validity>\n"
         "      <allow_rule>\n"
         "        " +
         kDomains + "\n" + Criteria("publish", role.publish, partitions) +
         Criteria("subscribe", role.subscribe, partitions) +
         "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

}  // namespace clrvis::cli
