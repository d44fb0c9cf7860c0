# Sourced by the bench scripts that run the sinter program on a scratch directory:
#   . "$(dirname "$0")/../prelude.sh" "$@"
# sets here (the script's directory), src (the repository), build (the first argument, default src/build) and
# out (a temporary directory removed on exit), with errexit, nounset and pipefail on.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
