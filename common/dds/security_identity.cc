#include "common/dds/security_identity.h"

#include <filesystem>

#include "common/dds/pki.h"
#include "common/util/text.h"

namespace lcerl::dds {
namespace {

namespace fs = std::filesystem;

// The text between <tag> and </tag>, or empty.
std::string Element(const std::string& xml, const std::string& tag) {
  const std::string open = "<" + tag + ">";
  const size_t from = xml.find(open);
  if (from == std::string::npos) return "";
  const size_t to = xml.find("</" + tag + ">", from);
  if (to == std::string::npos) return "";
  return xml.substr(from + open.size(), to - from - open.size());
}

// "2026-12-20T17:00:00" (UTC) as Unix seconds, or -1.
int64_t ParseUtcTimestamp(const std::string& text) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  return end == nullptr ? -1 : static_cast<int64_t>(timegm(&tm));
}

Status FileError(const std::string& path, const std::string& what) {
  return Status::InvalidArgument("DDS Security: " + path + ": " + what);
}

// OK when now_unix lies in [not_before, not_after]; else an error naming path.
Status CheckWindow(const std::string& path, int64_t not_before, int64_t not_after, int64_t now_unix) {
  if (now_unix > not_after) return FileError(path, "expired on " + pki::UtcTimestamp(not_after) + " UTC");
  if (now_unix < not_before) return FileError(path, "not valid before " + pki::UtcTimestamp(not_before) + " UTC");
  return Status::OK();
}

// The certificate's validity window, checked at now_unix.
Status CheckCertificateWindow(const std::string& path, const std::string& pem, int64_t now_unix) {
  auto validity = pki::ValidityOf(pem);
  if (!validity.ok()) return FileError(path, validity.status().message());
  return CheckWindow(path, validity->not_before_unix, validity->not_after_unix, now_unix);
}

}  // namespace

std::string DefaultSecurityIdentity(const std::string& role) {
  if (role == "learner" || role == "coordinator" || role == "worker") return role;
  if (role == "launcher" || role == "control") return "operator";
  return "monitor";
}

StatusOr<SecurityIdentity> LoadSecurityIdentity(const std::string& dir, const std::string& identity,
                                                int64_t now_unix) {
  std::error_code error;
  fs::path base = fs::absolute(dir, error);
  if (error || !fs::is_directory(base)) return FileError(dir, "not a directory (made by `lcerl security init`)");
  if (!fs::is_regular_file(base / kCertificateFile)) {
    if (!fs::is_directory(base / identity))
      return FileError(dir, "holds neither " + std::string(kCertificateFile) + " nor an identity '" + identity +
                                "' (`lcerl security init` or `add-worker` make them)");
    base /= identity;
  }
  SecurityIdentity id;
  id.dir = base.lexically_normal().string();
  id.ca = (base / kCaFile).string();
  id.permissions_ca = (base / kPermissionsCaFile).string();
  id.certificate = (base / kCertificateFile).string();
  id.private_key = (base / kPrivateKeyFile).string();
  id.governance = (base / kGovernanceFile).string();
  id.permissions = (base / kPermissionsFile).string();

  std::string text[6];
  const std::string* paths[6] = {&id.ca,         &id.certificate, &id.private_key,
                                 &id.governance, &id.permissions, &id.permissions_ca};
  for (int i = 0; i < 6; ++i) {
    auto read = ReadTextFile(*paths[i]);
    if (!read.ok()) return FileError(*paths[i], "missing or unreadable");
    text[i] = std::move(*read);
  }
  const std::string& ca = text[0];
  const std::string& certificate = text[1];

  if (Status s = CheckCertificateWindow(id.ca, ca, now_unix); !s.ok()) return s;
  if (Status s = CheckCertificateWindow(id.certificate, certificate, now_unix); !s.ok()) return s;
  if (Status s = pki::CheckIssuedBy(certificate, ca); !s.ok())
    return FileError(id.certificate, "not issued by the CA of " + id.ca + " (a certificate of another security directory?)");
  if (Status s = pki::CheckKeyMatches(certificate, text[2]); !s.ok())
    return FileError(id.private_key, s.message() + " (" + id.certificate + ")");
  auto subject = pki::SubjectName(certificate);
  if (!subject.ok()) return FileError(id.certificate, subject.status().message());
  id.subject = *subject;

  const std::string& permissions_ca = text[5];
  if (Status s = CheckCertificateWindow(id.permissions_ca, permissions_ca, now_unix); !s.ok()) return s;
  if (auto governance = pki::VerifySignedDocument(text[3], permissions_ca); !governance.ok())
    return FileError(id.governance, governance.status().message() + " (" + id.permissions_ca + ")");
  auto permissions = pki::VerifySignedDocument(text[4], permissions_ca);
  if (!permissions.ok()) return FileError(id.permissions, permissions.status().message() + " (" + id.permissions_ca + ")");
  if (Element(*permissions, "subject_name") != id.subject)
    return FileError(id.permissions, "grants '" + Element(*permissions, "subject_name") + "', not " + id.certificate +
                                         "'s subject '" + id.subject + "'");
  const int64_t not_before = ParseUtcTimestamp(Element(*permissions, "not_before"));
  const int64_t not_after = ParseUtcTimestamp(Element(*permissions, "not_after"));
  if (not_before < 0 || not_after < 0) return FileError(id.permissions, "no readable <validity>");
  if (Status s = CheckWindow(id.permissions, not_before, not_after, now_unix); !s.ok()) return s;
  return id;
}

void AddSecurityProperties(const SecurityIdentity& identity, eprosima::fastrtps::rtps::PropertyPolicy* properties) {
  auto& p = properties->properties();
  // Fast DDS reads only the URI form, file:// and an absolute path.
  const auto file = [](const std::string& path) { return "file://" + path; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(identity.ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(identity.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(identity.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(identity.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(identity.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(identity.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace lcerl::dds
