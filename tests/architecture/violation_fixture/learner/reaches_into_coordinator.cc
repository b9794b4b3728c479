// A fixture for Architecture.CheckerReportsAnIncludeAcrossRoles (never compiled): a learner source that includes a
// coordinator header, which the role graph forbids, next to includes it allows.
#include "learner/td3.h"
#include "common/util/status.h"
#include "coordinator/archive.h"
