#include "common/dds/security_setup.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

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
constexpr const char* kPermissionsCaKeyFile = "permissions_ca.key";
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
         // NONE: submessages are encrypted and authenticated (metadata_protection_kind below); Fast DDS 2.9 also
         // aborts on an assertion in SecurityManager::encode_rtps_message with RTPS protection and a discovery
         // server.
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

// A private file (a key) is created 0600, never readable by others, not even between its creation and a chmod;
// O_EXCL|O_NOFOLLOW: a file or symlink planted at its name is not followed or overwritten.
Status WritePrivateFile(const fs::path& path, const std::string& text) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) return Status::IOError(path.string() + ": cannot create it (" + std::strerror(errno) + ")");
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  const bool ok = done == text.size() && fsync(fd) == 0;
  close(fd);
  if (!ok) return Status::IOError(path.string() + ": cannot write it");
  return Status::OK();
}

Status Write(const fs::path& path, const std::string& text) { return WriteTextFileAtomically(path.string(), text); }

// A CA's certificate and key, as in a security root.
struct Authority {
  std::string certificate;
  std::string key;
};

// What a security root holds that identities are made from.
struct Root {
  Authority identity_ca;     // issues the certificates
  Authority permissions_ca;  // signs governance and permissions, issues nothing
  std::string governance_signed;
};

StatusOr<Root> ReadRoot(const fs::path& dir) {
  Root root;
  for (auto [file, text] :
       {std::pair{kCaFile, &root.identity_ca.certificate}, std::pair{kCaKeyFile, &root.identity_ca.key},
        std::pair{kPermissionsCaFile, &root.permissions_ca.certificate},
        std::pair{kPermissionsCaKeyFile, &root.permissions_ca.key},
        std::pair{kGovernanceFile, &root.governance_signed}}) {
    auto read = ReadTextFile((dir / file).string());
    if (!read.ok())
      return Status::NotFound((dir / file).string() + ": missing or unreadable (is " + dir.string() +
                              " a directory `lcerl security init` made?)");
    *text = std::move(*read);
  }
  return root;
}

// A day back from now: Fast DDS 2.9 reads the permissions' validity as local time (mktime), and hosts' clocks
// differ; a fresh identity must be valid at once everywhere.
constexpr int64_t kBackdateSeconds = 86400;

std::pair<int64_t, int64_t> Window(const SecurityValidity& validity) {
  const int64_t from = validity.not_before_unix != 0 ? validity.not_before_unix
                                                      : static_cast<int64_t>(std::time(nullptr)) - kBackdateSeconds;
  return {from, from + validity.valid_seconds};
}

StatusOr<Authority> NewAuthority(const std::string& common_name, const SecurityValidity& validity) {
  auto key = pki::NewPrivateKey();
  if (!key.ok()) return key.status();
  const auto [from, until] = Window(validity);
  pki::CertificateFields fields;
  fields.organization = kOrganization;
  fields.common_name = common_name;
  fields.not_before_unix = from;
  fields.not_after_unix = until;
  fields.certificate_authority = true;
  auto certificate = pki::IssueCertificate(fields, *key);
  if (!certificate.ok()) return certificate.status();
  return Authority{*certificate, *key};
}

Status WriteIdentity(const fs::path& dir, const Root& root, const std::string& name, SecurityRole role,
                     const SecurityValidity& validity) {
  const fs::path home = dir / name;
  std::error_code error;
  if (!fs::create_directory(home, error) || error)
    return Status::IOError(home.string() + ": cannot create it" + (error ? " (" + error.message() + ")" : ""));
  auto key = pki::NewPrivateKey();
  if (!key.ok()) return key.status();
  auto [from, until] = Window(validity);
  // Nothing outlives the CAs that vouch for it.
  for (const Authority* ca : {&root.identity_ca, &root.permissions_ca}) {
    auto ca_validity = pki::ValidityOf(ca->certificate);
    if (!ca_validity.ok()) return ca_validity.status();
    until = std::min(until, ca_validity->not_after_unix);
  }
  pki::CertificateFields fields;
  fields.organization = kOrganization;
  fields.common_name = name;
  fields.not_before_unix = from;
  fields.not_after_unix = until;
  auto certificate = pki::IssueCertificate(fields, *key, root.identity_ca.certificate, root.identity_ca.key);
  if (!certificate.ok()) return certificate.status();
  auto subject = pki::SubjectName(*certificate);
  if (!subject.ok()) return subject.status();
  const std::string permissions = PermissionsXml(name, *subject, role, from, until);
  auto permissions_signed = pki::SignDocument(permissions, root.permissions_ca.certificate, root.permissions_ca.key);
  if (!permissions_signed.ok()) return permissions_signed.status();
  for (Status s : {Write(home / kCaFile, root.identity_ca.certificate),
                   Write(home / kPermissionsCaFile, root.permissions_ca.certificate),
                   Write(home / kGovernanceFile, root.governance_signed), Write(home / kCertificateFile, *certificate),
                   WritePrivateFile(home / kPrivateKeyFile, *key), Write(home / kPermissionsXml, permissions),
                   Write(home / kPermissionsFile, *permissions_signed),
                   Write(home / kRoleFile, std::string(SecurityRoleName(role)) + "\n")})
    if (!s.ok()) return s;
  return Status::OK();
}

// A file name of an identity's or the root's own would make the root look like an identity directory.
bool IsIdentityName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (const char* reserved : {".pem", ".key", ".p7s", ".xml", ".tmp"})
    if (name.size() >= std::strlen(reserved) && name.compare(name.size() - std::strlen(reserved), std::string::npos, reserved) == 0)
      return false;
  if (name == kRoleFile) return false;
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

  auto identity_ca = NewAuthority("lcerl identity CA", validity);
  if (!identity_ca.ok()) return identity_ca.status();
  auto permissions_ca = NewAuthority("lcerl permissions CA", validity);
  if (!permissions_ca.ok()) return permissions_ca.status();
  const std::string governance = GovernanceXml();
  auto governance_signed = pki::SignDocument(governance, permissions_ca->certificate, permissions_ca->key);
  if (!governance_signed.ok()) return governance_signed.status();
  for (Status s : {WritePrivateFile(root / kCaKeyFile, identity_ca->key), Write(root / kCaFile, identity_ca->certificate),
                   WritePrivateFile(root / kPermissionsCaKeyFile, permissions_ca->key),
                   Write(root / kPermissionsCaFile, permissions_ca->certificate), Write(root / kGovernanceXml, governance),
                   Write(root / kGovernanceFile, *governance_signed)})
    if (!s.ok()) return s;
  const Root made{*identity_ca, *permissions_ca, *governance_signed};
  for (SecurityRole role : roles)
    if (Status s = WriteIdentity(root, made, std::string(SecurityRoleName(role)), role, validity); !s.ok()) return s;
  return Status::OK();
}

Status AddSecurityIdentity(const std::string& dir, const std::string& name, SecurityRole role,
                           const SecurityValidity& validity) {
  if (!IsIdentityName(name))
    return Status::InvalidArgument("identity name '" + name + "': use letters, digits, '-', '_' and '.'");
  const fs::path root(dir);
  if (fs::exists(root / name)) return Status::InvalidArgument((root / name).string() + " exists already");
  auto read = ReadRoot(root);
  if (!read.ok()) return read.status();
  return WriteIdentity(root, *read, name, role, validity);
}

}  // namespace lcerl::dds
