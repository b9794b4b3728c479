#!/usr/bin/env bash
# Set-up (deploy/setup.sh), then the whole test suite. This is what CI runs (.ci/run).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/setup.sh"
# Test-only: headless Chromium renders report.html (tests/cli/report_html_test.cc).
bash "$repo/deploy/install_packages.sh" chromium
cd "${LCERL_BUILD_DIR:-$repo/build}"
ctest --output-on-failure -j "${LCERL_TEST_JOBS:-2}"
