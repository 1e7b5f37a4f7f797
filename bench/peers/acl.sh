#!/usr/bin/env bash
# ACL 2.1 side by side with quatvk on the same clips (bench/peers/acl_peer.cpp). Not part of the
# CMake build: ACL and RTM are never vendored; point this at checkouts of them and at an
# installed quatvk (cmake --install ... --prefix QUATVK_PREFIX, with quatvk-assimp).
#
#   bench/peers/acl.sh ACL_DIR RTM_DIR QUATVK_PREFIX FILE... [--unit METERS_PER_UNIT]
#
# ACL_DIR: github.com/nfrechette/acl (tag v2.1.x), RTM_DIR: github.com/nfrechette/rtm (the commit
# ACL pins in external/rtm). --unit: meters per asset unit (CMU BVH: 0.0564), which scales
# quatvk's 0.1 mm precision and 3 cm shell into the asset's units. Environment: CXX (g++),
# BUILD_DIR (where the program is kept; by default a temporary directory, removed after).
set -euo pipefail

die() { echo "acl.sh: $*" >&2; exit 2; }
[[ $# -ge 4 ]] || die "usage: acl.sh ACL_DIR RTM_DIR QUATVK_PREFIX FILE... [--unit METERS_PER_UNIT]"
acl=$1 rtm=$2 prefix=$3
shift 3
[[ -f $acl/includes/acl/version.h ]] || die "$acl is not an ACL checkout (no includes/acl/version.h)"
[[ -f $rtm/includes/rtm/version.h ]] || die "$rtm is not an RTM checkout (no includes/rtm/version.h)"
# The program checks its own arguments too; these fail before the (slow) compile.
nfiles=0
for ((i = 1; i <= $#; ++i)); do
    a=${!i}
    if [[ $a == --unit ]]; then
        ((++i)); u=${!i:-}
        if ! [[ $u =~ ^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$ ]] || ! awk "BEGIN{exit !($u > 0)}"; then
            die "--unit needs a positive number, got '${u}'"
        fi
    elif [[ $a == --* ]]; then die "unknown option $a"
    else [[ -r $a ]] || die "cannot read $a"; ((++nfiles)); fi
done
((nfiles > 0)) || die "no input FILE"

# The install writes lib/pkgconfig or lib/<multiarch>/pkgconfig (GNUInstallDirs): search both.
pcdirs=$(find "$prefix" -maxdepth 3 -name quatvk.pc -printf '%h:' 2>/dev/null || true)
[[ -n $pcdirs ]] || die "$prefix has no quatvk.pc (cmake --install BUILD --prefix $prefix)"
export PKG_CONFIG_PATH=${pcdirs}${PKG_CONFIG_PATH:-}
pkg-config --exists quatvk-assimp || die "$prefix has no quatvk-assimp.pc (configure quatvk with QUATVK_ASSIMP=ON)"

version() {  # NAME DIR HEADER PREFIX: the header's numbers, and git's where DIR is a work tree
    local v
    v=$(sed -n "s/^#define $4_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\).*/\2/p" "$2/includes/$3" | paste -sd.)
    local top  # git's word only where DIR is the top of its own work tree, not inside another
    top=$(git -C "$2" rev-parse --show-toplevel 2>/dev/null || true)
    if [[ -n $top && $(realpath "$top") == "$(realpath "$2")" ]]; then
        v+=" (git $(git -C "$2" describe --tags --always 2>/dev/null) $(git -C "$2" rev-parse HEAD))"
    fi
    echo "peer: $1 $v"
}
version ACL "$acl" acl/version.h ACL
version RTM "$rtm" rtm/version.h RTM
echo "quatvk: $(pkg-config --modversion quatvk) at $prefix"

if [[ -n ${BUILD_DIR:-} ]]; then out=$BUILD_DIR; mkdir -p "$out"
else out=$(mktemp -d); trap 'rm -rf "$out"' EXIT; fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# quatvk before quatvk-assimp: pkg-config then writes -ltinygltf before -lassimp, which quatvk
# needs (Debian's libdraco, under libassimp, exports another tinygltf; see quatvk's CMakeLists).
# shellcheck disable=SC2046  # pkg-config's flags are meant to split
"${CXX:-g++}" -std=c++20 -O2 -DNDEBUG -isystem "$acl/includes" -isystem "$rtm/includes" \
    "$here/acl_peer.cpp" -o "$out/acl_peer" $(pkg-config --cflags --libs quatvk quatvk-assimp) -lpthread
"$out/acl_peer" "$@"
