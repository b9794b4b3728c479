#!/usr/bin/env bash
# Set-up (deploy/setup.sh), then the whole test suite. This is what CI runs (.ci/run).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/setup.sh"
cd "${LCERL_BUILD_DIR:-$repo/build}"
ctest --output-on-failure -j "${LCERL_TEST_JOBS:-2}"
