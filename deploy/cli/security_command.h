// `lcerl security init DIR [--roles learner,coordinator,worker,operator,monitor] [--days N]`: a CA, the governance
// and one identity per role in DIR (common/dds/security_setup.h says what each may publish).
// `lcerl security add-worker DIR NAME [--role R] [--days N]`: one more identity (a worker host's, by default),
// signed by DIR's CA; copy DIR/NAME to that host and give it `--security DIR/NAME`.
// `lcerl security check DIR [--identity NAME]`: checks one identity's files as a process would at start.
// Exit codes as every lcerl command: 0, 2 for bad usage, 1 when the files cannot be made or do not check.
#pragma once

namespace lcerl {

// argv as given to `lcerl`: argv[1] == "security".
int RunSecurityCommand(int argc, char** argv);

}  // namespace lcerl
