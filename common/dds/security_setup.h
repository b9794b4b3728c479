// Security setup: what `lcerl security init` and `lcerl security add-worker` write (docs/security.md).
//   DIR/ca.pem, DIR/ca.key           the identity CA: it issues every identity's certificate
//   DIR/permissions_ca.pem, .key     the permissions CA: it signs the governance and each permissions file, and
//                                    nothing else (security_identity.h says why there are two); both keys are
//                                    mode 0600 and stay on the machine where identities are added
//   DIR/governance.xml, .p7s         one rule for every domain and topic: no unauthenticated participant, reads
//                                    and writes access-controlled; discovery, liveliness, every submessage and
//                                    every payload encrypted and authenticated (AES-GCM). Not RTPS protection
//                                    (whole messages): submessage protection already covers each, and Fast DDS
//                                    2.9 aborts on an assertion with RTPS protection and a discovery server.
//   DIR/<identity>/                  one process's files (security_identity.h)
// Validity starts a day back (Fast DDS reads permission times as local time; clocks differ) and ends with the
// --days asked, or with the CAs, whichever is first.
// Permissions by role: every identity may read every lcerl topic; what it may write is its role's:
//   learner      lcerl/weights lcerl/actors lcerl/state_replies lcerl/learner_reports lcerl/status/learner
//   coordinator  lcerl/tasks lcerl/state_requests lcerl/sgd_requests lcerl/learner_commands lcerl/control
//                lcerl/status/coordinator
//   worker       lcerl/transitions lcerl/task_results lcerl/status/worker
//   operator     lcerl/control (the launcher; `lcerl-topics control`)
//   monitor      nothing
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/status.h"

namespace lcerl::dds {

enum class SecurityRole { kLearner, kCoordinator, kWorker, kOperator, kMonitor };

const std::vector<SecurityRole>& AllSecurityRoles();
std::string_view SecurityRoleName(SecurityRole role);
StatusOr<SecurityRole> ParseSecurityRole(std::string_view name);  // InvalidArgument naming the known roles
// The topics an identity of this role may publish.
std::vector<std::string> PublishedTopics(SecurityRole role);

struct SecurityValidity {
  int64_t not_before_unix = 0;  // 0: now
  int64_t valid_seconds = 365 * 86400;
};

// Makes DIR (which must not hold a CA yet) with a CA, the governance and one identity per role, named by role.
Status InitSecurityDir(const std::string& dir, const std::vector<SecurityRole>& roles,
                       const SecurityValidity& validity = {});

// One more identity in DIR, signed by DIR's CA: DIR/<name>/ with role's permissions. Name: letters, digits, '-',
// '_' and '.'; not one that exists.
Status AddSecurityIdentity(const std::string& dir, const std::string& name, SecurityRole role,
                           const SecurityValidity& validity = {});

}  // namespace lcerl::dds
