// SecurityIdentity: the DDS Security files one process presents (docs/security.md), found and checked before
// Fast DDS sees them -- its own error for any of them is "initialization error", naming nothing -- and the
// participant properties that turn on its authentication (PKI-DH), access control and encryption (AES-GCM) plugins.
//
// An identity's directory, self-contained so that it can be copied to the host that uses it:
//   ca.pem (the identity CA)  permissions_ca.pem  governance.p7s  cert.pem  key.pem  permissions.p7s
//   (and permissions.xml, role: for people to read)
// Two CAs: the identity CA issues certificates, the permissions CA signs governance and permissions and nothing
// else. With one CA for both, any identity could sign permissions of its own that chain to it, and Fast DDS 2.9
// would take them (CVE-2023-24010); its certificate does not chain to the permissions CA.
// `lcerl security init DIR` makes DIR/<identity>/ for each role, beside the CA (security_setup.h).
#pragma once

#include <fastrtps/rtps/attributes/PropertyPolicy.h>

#include <cstdint>
#include <ctime>
#include <string>

#include "common/util/status.h"

namespace lcerl::dds {

inline constexpr const char* kCaFile = "ca.pem";
inline constexpr const char* kPermissionsCaFile = "permissions_ca.pem";
inline constexpr const char* kGovernanceFile = "governance.p7s";
inline constexpr const char* kCertificateFile = "cert.pem";
inline constexpr const char* kPrivateKeyFile = "key.pem";
inline constexpr const char* kPermissionsFile = "permissions.p7s";

struct SecurityIdentity {
  std::string dir;          // absolute; the paths below are in it
  std::string ca;
  std::string permissions_ca;
  std::string certificate;
  std::string private_key;
  std::string governance;
  std::string permissions;
  std::string subject;      // the certificate's subject, RFC 2253 ("CN=worker,O=lcerl")
};

// The identity a process of this role uses when given a security root: learner, coordinator, worker; the
// launcher and `lcerl-topics control` are "operator" (read everything, write run control); other tools "monitor".
std::string DefaultSecurityIdentity(const std::string& role);

// dir is one identity's directory (it holds cert.pem), or the root `lcerl security init` made, whose
// subdirectory `identity` is then used. Checked: every file is there; cert.pem is issued by ca.pem and valid at
// now_unix; key.pem is cert.pem's key; governance.p7s and permissions.p7s were signed with permissions_ca.pem's
// key; the permissions grant cert.pem's subject and are valid at now_unix. Errors name the file and what is wrong.
StatusOr<SecurityIdentity> LoadSecurityIdentity(const std::string& dir, const std::string& identity,
                                                int64_t now_unix = static_cast<int64_t>(std::time(nullptr)));

// The participant properties of the three builtin plugins, pointing at identity's files.
void AddSecurityProperties(const SecurityIdentity& identity, eprosima::fastrtps::rtps::PropertyPolicy* properties);

}  // namespace lcerl::dds
