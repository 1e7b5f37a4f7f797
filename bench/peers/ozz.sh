#!/usr/bin/env bash
# ozz-animation 0.16 side by side with quatvk on the default crowd's clips and on FILEs
# (bench/peers/ozz_peer.cpp). Not part of the CMake build: ozz is never vendored; point this at an
# ozz source tree (or a bare git clone of it) and at an installed quatvk (cmake --install ...
# --prefix QUATVK_PREFIX; with quatvk-assimp when FILEs are not glTF).
#
#   bench/peers/ozz.sh OZZ_SRC_DIR QUATVK_PREFIX [FILE... [--unit METERS_PER_UNIT]]
#
# OZZ_SRC_DIR: github.com/guillaumeblanc/ozz-animation (0.16.x), a checkout, or a bare git
# directory, whose newest 0.16.x tag (else HEAD) is extracted, media/ left out (large files that a
# partial clone may lack). ozz's runtime and offline libraries are built in BUILD_DIR/ozz-build
# (samples, howtos, tests, tools, fbx and gltf off: nothing is downloaded). --unit: meters per
# asset unit (CMU BVH: 0.0564), which scales quatvk's 0.1 mm precision and 3 cm shell into the
# asset's units. Environment: CXX (g++), BUILD_DIR (default /tmp/quatvk-ozz-peer, reused: the
# ozz build is incremental), JOBS (parallel build jobs, default nproc).
set -euo pipefail

die() { echo "ozz.sh: $*" >&2; exit 2; }
[[ $# -ge 2 ]] || die "usage: ozz.sh OZZ_SRC_DIR QUATVK_PREFIX [FILE... [--unit METERS_PER_UNIT]]"
ozz=$1 prefix=$2
shift 2
# The program checks its own arguments too; these fail before the (slow) builds.
nfiles=0 unit=
for ((i = 1; i <= $#; ++i)); do
    a=${!i}
    if [[ $a == --unit ]]; then
        ((++i)); unit=${!i:-}
        if ! [[ $unit =~ ^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$ ]] || ! awk "BEGIN{exit !($unit > 0)}"; then
            die "--unit needs a positive number, got '${unit}'"
        fi
    elif [[ $a == -* ]]; then die "unknown option $a"
    else [[ -r $a ]] || die "cannot read $a"; ((++nfiles)); fi
done
[[ -z $unit || $nfiles -gt 0 ]] || die "--unit applies to FILEs; none given"
[[ -d $ozz ]] || die "$ozz is not a directory"

# The install writes lib/pkgconfig or lib/<multiarch>/pkgconfig (GNUInstallDirs): search both.
pcdirs=$(find "$prefix"/lib*/pkgconfig "$prefix"/lib*/*/pkgconfig -maxdepth 1 -name quatvk.pc -printf '%h:' 2>/dev/null || true)
[[ -n $pcdirs ]] || die "$prefix has no quatvk.pc (cmake --install BUILD --prefix $prefix)"
export PKG_CONFIG_PATH=${pcdirs}${PKG_CONFIG_PATH:-}
modules=quatvk defines=()
if ((nfiles > 0)); then
    pkg-config --exists quatvk-assimp || die "$prefix has no quatvk-assimp.pc (configure quatvk with QUATVK_ASSIMP=ON)"
    modules="quatvk quatvk-assimp" defines=(-DOZZ_PEER_ASSIMP)
fi

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$(realpath -m "${BUILD_DIR:-/tmp/quatvk-ozz-peer}")
case $out/ in "$(cd "$here/../.." && pwd)"/*) die "BUILD_DIR $out is inside the repository" ;; esac
mkdir -p "$out"

# A bare git directory: extract a tree of it (0.16.x tag preferred) into BUILD_DIR/ozz-src.
describe=
if [[ ! -f $ozz/CMakeLists.txt ]] && git --git-dir="$ozz" rev-parse --git-dir >/dev/null 2>&1; then
    ref=$(git --git-dir="$ozz" tag --list '0.16.*' --sort=-v:refname | head -n1)
    ref=${ref:-HEAD}
    commit=$(git --git-dir="$ozz" rev-parse "$ref^{commit}")
    describe="git $(git --git-dir="$ozz" describe --tags --always "$commit") $commit"
    src=$out/ozz-src
    if [[ $(cat "$src/.commit" 2>/dev/null) != "$commit" ]]; then
        rm -rf "$src" && mkdir -p "$src"
        # (git archive of a partial clone names the media blobs it lacks even when they are
        # excluded, and exits 0: its messages go to a log, shown only on failure.)
        git --git-dir="$ozz" archive "$commit" -- . ':(exclude)media' 2>"$out/ozz-archive.log" | tar -x -C "$src" \
            || { cat "$out/ozz-archive.log" >&2; echo "ozz.sh: extracting $commit failed" >&2; exit 1; }
        echo "$commit" >"$src/.commit"
    fi
    ozz=$src
elif git -C "$ozz" rev-parse --git-dir >/dev/null 2>&1; then
    describe="git $(git -C "$ozz" describe --tags --always 2>/dev/null) $(git -C "$ozz" rev-parse HEAD)"
fi
[[ -f $ozz/include/ozz/animation/runtime/animation.h ]] || die "$ozz is not an ozz-animation source tree"
version=$(sed -n 's/^set(OZZ_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)).*/\2/p' "$ozz/CMakeLists.txt" | paste -sd.)
echo "peer: ozz-animation ${version:-?}${describe:+ ($describe)} at $ozz"
[[ $version == 0.16.* ]] || echo "ozz.sh: warning: ozz_peer.cpp is written for ozz 0.16, this is ${version:-unknown}" >&2
echo "quatvk: $(pkg-config --modversion quatvk) at $prefix"

# ozz's three libraries, static, Release; its CMake adds -Werror (a newer compiler may need a patch).
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$ozz" -B "$out/ozz-build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF \
    -Dozz_build_samples=OFF -Dozz_build_howtos=OFF -Dozz_build_tests=OFF -Dozz_build_tools=OFF \
    -Dozz_build_fbx=OFF -Dozz_build_gltf=OFF -Dozz_build_data=OFF -Dozz_build_postfix=OFF >"$out/ozz-configure.log" 2>&1 \
    || { tail -n 20 "$out/ozz-configure.log" >&2; echo "ozz.sh: configuring ozz failed ($out/ozz-configure.log)" >&2; exit 1; }
cmake --build "$out/ozz-build" -j "${JOBS:-$(nproc)}" --target ozz_animation_offline ozz_animation ozz_base >"$out/ozz-build.log" 2>&1 \
    || { tail -n 20 "$out/ozz-build.log" >&2; echo "ozz.sh: building ozz failed ($out/ozz-build.log)" >&2; exit 1; }
lib=$out/ozz-build/src
# quatvk before quatvk-assimp: pkg-config then writes -ltinygltf before -lassimp, which quatvk
# needs (Debian's libdraco, under libassimp, exports another tinygltf; see quatvk's CMakeLists).
# shellcheck disable=SC2046,SC2086  # pkg-config's flags and the module list are meant to split
"${CXX:-g++}" -std=c++20 -O2 -DNDEBUG "${defines[@]}" -isystem "$ozz/include" "$here/ozz_peer.cpp" -o "$out/ozz_peer" \
    -L"$lib/animation/offline" -L"$lib/animation/runtime" -L"$lib/base" -lozz_animation_offline -lozz_animation -lozz_base \
    $(pkg-config --cflags --libs $modules) -lpthread
exec "$out/ozz_peer" "$@"
