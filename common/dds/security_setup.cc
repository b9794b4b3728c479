#include "common/dds/security_setup.h"

#include <sys/stat.h>

#include <cctype>
#include <ctime>
#include <filesystem>

#include "common/dds/pki.h"
#include "common/dds/security_identity.h"
#include "common/dds/topics.h"
#include "common/util/text.h"

namespace lcerl::dds {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOrganization = "lcerl";
constexpr const char* kCaKeyFile = "ca.key";
constexpr const char* kGovernanceXml = "governance.xml";
constexpr const char* kPermissionsXml = "permissions.xml";
constexpr const char* kRoleFile = "role";
constexpr const char* kXmlHead =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n";
// Every DDS domain id: a run's domain is a flag, and one CA serves them all.
constexpr const char* kAllDomains = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

std::string GovernanceXml() {
  // Element order as the DDS Security 1.1 schema (and Fast DDS's parser) requires.
  return std::string(kXmlHead) +
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + kAllDomains + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         // NONE: Fast DDS 2.9 aborts on an assertion in SecurityManager::encode_rtps_message when RTPS protection
         // meets a discovery server. Submessages are encrypted and authenticated instead (metadata below).
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string TopicList(const std::vector<std::string>& topics) {
  std::string xml = "<topics>";
  for (const std::string& t : topics) xml += "<topic>" + t + "</topic>";
  return xml + "</topics>";
}

std::string PermissionsXml(const std::string& name, const std::string& subject, SecurityRole role,
                           int64_t not_before, int64_t not_after) {
  std::vector<std::string> every_topic;
  for (const TopicInfo& t : AllTopics()) every_topic.emplace_back(t.name);
  const std::vector<std::string> published = PublishedTopics(role);
  std::string rule = "      <allow_rule>\n        " + std::string(kAllDomains) + "\n";
  if (!published.empty()) rule += "        <publish>" + TopicList(published) + "</publish>\n";
  rule += "        <subscribe>" + TopicList(every_topic) + "</subscribe>\n      </allow_rule>\n";
  return std::string(kXmlHead) +
         "  <permissions>\n"
         "    <grant name=\"lcerl-" + name + "\">\n"
         "      <subject_name>" + subject + "</subject_name>\n"
         "      <validity><not_before>" + pki::UtcTimestamp(not_before) + "</not_before><not_after>" +
         pki::UtcTimestamp(not_after) + "</not_after></validity>\n" + rule +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

Status Write(const fs::path& path, const std::string& text, bool secret = false) {
  if (Status s = WriteTextFileAtomically(path.string(), text); !s.ok()) return s;
  if (secret && chmod(path.c_str(), 0600) != 0) return Status::IOError(path.string() + ": cannot make it private");
  return Status::OK();
}

struct Ca {
  std::string certificate;
  std::string key;
  std::string governance_signed;
};

StatusOr<Ca> ReadCa(const fs::path& dir) {
  Ca ca;
  for (auto [file, text] : {std::pair{kCaFile, &ca.certificate}, std::pair{kCaKeyFile, &ca.key},
                            std::pair{kGovernanceFile, &ca.governance_signed}}) {
    auto read = ReadTextFile((dir / file).string());
    if (!read.ok())
      return Status::NotFound((dir / file).string() + ": missing or unreadable (is " + dir.string() +
                              " a directory `lcerl security init` made?)");
    *text = std::move(*read);
  }
  return ca;
}

std::pair<int64_t, int64_t> Window(const SecurityValidity& validity) {
  const int64_t from = validity.not_before_unix != 0 ? validity.not_before_unix : static_cast<int64_t>(std::time(nullptr));
  return {from, from + validity.valid_seconds};
}

Status WriteIdentity(const fs::path& dir, const Ca& ca, const std::string& name, SecurityRole role,
                     const SecurityValidity& validity) {
  const fs::path home = dir / name;
  std::error_code error;
  if (!fs::create_directory(home, error) || error)
    return Status::IOError(home.string() + ": cannot create it" + (error ? " (" + error.message() + ")" : ""));
  auto key = pki::NewPrivateKey();
  if (!key.ok()) return key.status();
  const auto [from, until] = Window(validity);
  pki::CertificateFields fields;
  fields.organization = kOrganization;
  fields.common_name = name;
  fields.not_before_unix = from;
  fields.not_after_unix = until;
  auto certificate = pki::IssueCertificate(fields, *key, ca.certificate, ca.key);
  if (!certificate.ok()) return certificate.status();
  auto subject = pki::SubjectName(*certificate);
  if (!subject.ok()) return subject.status();
  const std::string permissions = PermissionsXml(name, *subject, role, from, until);
  auto permissions_signed = pki::SignDocument(permissions, ca.certificate, ca.key);
  if (!permissions_signed.ok()) return permissions_signed.status();
  for (Status s : {Write(home / kCaFile, ca.certificate), Write(home / kGovernanceFile, ca.governance_signed),
                   Write(home / kCertificateFile, *certificate), Write(home / kPrivateKeyFile, *key, true),
                   Write(home / kPermissionsXml, permissions), Write(home / kPermissionsFile, *permissions_signed),
                   Write(home / kRoleFile, std::string(SecurityRoleName(role)) + "\n")})
    if (!s.ok()) return s;
  return Status::OK();
}

bool IsIdentityName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') return false;
  return true;
}

}  // namespace

const std::vector<SecurityRole>& AllSecurityRoles() {
  static const std::vector<SecurityRole> roles{SecurityRole::kLearner, SecurityRole::kCoordinator,
                                               SecurityRole::kWorker, SecurityRole::kOperator, SecurityRole::kMonitor};
  return roles;
}

std::string_view SecurityRoleName(SecurityRole role) {
  switch (role) {
    case SecurityRole::kLearner: return "learner";
    case SecurityRole::kCoordinator: return "coordinator";
    case SecurityRole::kWorker: return "worker";
    case SecurityRole::kOperator: return "operator";
    case SecurityRole::kMonitor: return "monitor";
  }
  return "?";
}

StatusOr<SecurityRole> ParseSecurityRole(std::string_view name) {
  for (SecurityRole role : AllSecurityRoles())
    if (SecurityRoleName(role) == name) return role;
  return Status::InvalidArgument("unknown security role '" + std::string(name) +
                                 "' (known: learner, coordinator, worker, operator, monitor)");
}

std::vector<std::string> PublishedTopics(SecurityRole role) {
  std::vector<TopicId> ids;
  switch (role) {
    case SecurityRole::kLearner:
      ids = {TopicId::kWeights, TopicId::kActors, TopicId::kStateReplies, TopicId::kLearnerReports,
             TopicId::kLearnerStatus};
      break;
    case SecurityRole::kCoordinator:
      ids = {TopicId::kTasks, TopicId::kStateRequests, TopicId::kSgdRequests, TopicId::kLearnerCommands,
             TopicId::kControl, TopicId::kCoordinatorStatus};
      break;
    case SecurityRole::kWorker: ids = {TopicId::kTransitions, TopicId::kTaskResults, TopicId::kWorkerStatus}; break;
    case SecurityRole::kOperator: ids = {TopicId::kControl}; break;
    case SecurityRole::kMonitor: break;
  }
  std::vector<std::string> names;
  for (TopicId id : ids) names.emplace_back(Info(id).name);
  return names;
}

Status InitSecurityDir(const std::string& dir, const std::vector<SecurityRole>& roles,
                       const SecurityValidity& validity) {
  const fs::path root(dir);
  if (fs::exists(root / kCaFile))
    return Status::InvalidArgument(dir + " already holds a CA (" + (root / kCaFile).string() +
                                   "); add identities with `lcerl security add-worker`");
  std::error_code error;
  fs::create_directories(root, error);
  if (error) return Status::IOError(dir + ": cannot create it (" + error.message() + ")");
  if (roles.empty()) return Status::InvalidArgument("lcerl security init: no role to make an identity for");

  auto key = pki::NewPrivateKey();
  if (!key.ok()) return key.status();
  const auto [from, until] = Window(validity);
  pki::CertificateFields fields;
  fields.organization = kOrganization;
  fields.common_name = "lcerl CA";
  fields.not_before_unix = from;
  fields.not_after_unix = until;
  fields.certificate_authority = true;
  auto certificate = pki::IssueCertificate(fields, *key);
  if (!certificate.ok()) return certificate.status();
  const std::string governance = GovernanceXml();
  auto governance_signed = pki::SignDocument(governance, *certificate, *key);
  if (!governance_signed.ok()) return governance_signed.status();
  for (Status s : {Write(root / kCaKeyFile, *key, true), Write(root / kCaFile, *certificate),
                   Write(root / kGovernanceXml, governance), Write(root / kGovernanceFile, *governance_signed)})
    if (!s.ok()) return s;
  const Ca ca{*certificate, *key, *governance_signed};
  for (SecurityRole role : roles)
    if (Status s = WriteIdentity(root, ca, std::string(SecurityRoleName(role)), role, validity); !s.ok()) return s;
  return Status::OK();
}

Status AddSecurityIdentity(const std::string& dir, const std::string& name, SecurityRole role,
                           const SecurityValidity& validity) {
  if (!IsIdentityName(name))
    return Status::InvalidArgument("identity name '" + name + "': use letters, digits, '-', '_' and '.'");
  const fs::path root(dir);
  if (fs::exists(root / name)) return Status::InvalidArgument((root / name).string() + " exists already");
  auto ca = ReadCa(root);
  if (!ca.ok()) return ca.status();
  return WriteIdentity(root, *ca, name, role, validity);
}

}  // namespace lcerl::dds
