#!/usr/bin/env bash
# Fresh-machine entry point: installs the packages (make, compiler, libraries), then runs
# `make TARGET` (default: demo). Usage: bash scripts/bootstrap.sh [make targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
exec make "${@:-demo}"
