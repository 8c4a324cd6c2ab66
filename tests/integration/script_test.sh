# Sourced by the script tests (`. "$(dirname "$0")/script_test.sh" "$1"`): strict unset
# variables, the build folder ctest passes, the repository root, a fresh work folder, the build
# the scripts are to use, and fail().
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export MPSFEM_BUILD_DIR=$build
fail() { echo "FAIL: $*"; exit 1; }
