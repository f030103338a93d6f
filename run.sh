#!/usr/bin/env bash
# vibrobed run command: installs what is missing, builds, then runs `vibrobed` with the args.
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/build.sh"
exec "$root/build/app/vibrobed" "$@"
