#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Optional: the packages scripts/fuzz.sh needs beyond scripts/setup.sh's (clang and its libFuzzer
# and sanitizer runtimes), installed by setup.sh with them. Idempotent, like setup.sh.
set -euo pipefail
exec bash "$(dirname "$0")/setup.sh" clang libclang-rt-14-dev
