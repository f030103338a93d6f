#!/usr/bin/env bash
# vibrobed test command: installs what is missing, builds, runs the default ctest suite
# (everything but the `long` and `stress` labels). Extra args go to ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j2 -LE 'long|stress' --timeout 900 "$@"
