#!/usr/bin/env bash
# Builds tests/consumer against quatvk one way and runs it (ctest's "consumer: *" tests,
# registered in tests/CMakeLists.txt); arguments are name=value:
#   run.sh install          build= source= prefix= [config=]  cmake --install <build>, then check the tree
#   run.sh find_package     work= prefix= generator= cxx= [config=]
#   run.sh add_subdirectory work= source= generator= cxx= [config=]
#   run.sh pkg-config       work= prefix= cxx= pkg_config=    $(pkg-config --cflags --libs quatvk)
# Where the installed tree has the optional importer (quatvk::assimp, QUATVK_ASSIMP), find_package
# and pkg-config also build and run consumer_assimp against it. add_subdirectory builds quatvk with
# QUATVK_ASSIMP=OFF and then runs the find_package and pkg-config consumers against the tree its
# install makes: the package without the importer, as it was before there was one.
# The program runs twice: plainly (must exit 0) and with --corrupt (must exit 1). Where it prints
# "skipped: " (no Vulkan device) this script stops there and ctest reports the test as skipped.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mode=${1:?mode}
shift
work='' source='' build='' prefix='' generator='' cxx='' config='' pkg_config=''
for arg in "$@"; do
  case $arg in
    work=* | source=* | build=* | prefix=* | generator=* | cxx=* | config=* | pkg_config=*)
      printf -v "${arg%%=*}" '%s' "${arg#*=}" ;;
    *) echo "run.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Runs the consumer program, then with --corrupt.
run_program() {
  local app=$1 out rc=0
  echo "+ $app"
  out=$("$app") || rc=$?
  echo "$out"
  if grep -q '^skipped: ' <<<"$out"; then
    exit 0
  fi
  [ "$rc" -eq 0 ] || fail "$app exited with $rc"
  rc=0
  echo "+ $app --corrupt"
  out=$("$app" --corrupt) || rc=$?
  echo "$out"
  [ "$rc" -eq 1 ] || fail "$app --corrupt exited with $rc, expected 1: the check must be able to fail"
}

configure() {
  local args=(-S "$here" -B "$work" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" -DCONSUMER_WERROR=ON)
  [ -z "$config" ] || args+=(-DCMAKE_BUILD_TYPE="$config")
  echo "+ cmake ${args[*]} $*"
  cmake "${args[@]}" "$@"
}

build() {
  cmake --build "$work" ${config:+--config "$config"}
}

# The consumer against the installed tree under $prefix, with find_package (and consumer_assimp
# where the tree has the importer; where it has not, COMPONENTS assimp must fail, saying why).
consume_find_package() {
  rm -rf "$work"
  local assimp=OFF
  [ -z "$(find "$prefix" -name quatvkAssimpTargets.cmake)" ] || assimp=ON
  configure -DQUATVK_CONSUMER_MODE=find_package -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
    -DCONSUMER_ASSIMP=$assimp
  grep -q "^quatvk_DIR:PATH=$prefix/" "$work/CMakeCache.txt" || fail "quatvk was not found under $prefix"
  build
  if [ $assimp = ON ]; then
    run_program "$work/consumer_assimp"
  else
    local log=$work/components.log
    if configure -DQUATVK_CONSUMER_MODE=find_package -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
      -DCONSUMER_ASSIMP=ON >"$log" 2>&1; then
      fail "find_package(quatvk COMPONENTS assimp) succeeded on a tree without the importer"
    fi
    grep -q "built without its assimp importer" "$log" || fail "find_package(quatvk COMPONENTS assimp) failed without saying why: $(cat "$log")"
    echo "find_package(quatvk COMPONENTS assimp) fails here, as it must, saying: quatvk was built without its assimp importer"
    configure -DQUATVK_CONSUMER_MODE=find_package -DCMAKE_PREFIX_PATH="$prefix" -DCONSUMER_ASSIMP=OFF >/dev/null
  fi
  run_program "$work/consumer"
}

# The consumer compiled with a plain command line from pkg-config (and consumer_assimp from
# quatvk-assimp.pc where the tree has it).
consume_pkg_config() {
  rm -rf "$work"
  mkdir -p "$work"
  local pc
  pc=$(find "$prefix" -name quatvk.pc)
  [ -n "$pc" ] || fail "no quatvk.pc under $prefix"
  export PKG_CONFIG_PATH
  PKG_CONFIG_PATH=$(dirname "$pc")
  local name src flags cmd
  for name in consumer consumer_assimp; do
    if [ $name = consumer_assimp ]; then
      [ -e "$PKG_CONFIG_PATH/quatvk-assimp.pc" ] || continue
      src=$here/assimp_main.cpp
      flags=$("$pkg_config" --cflags --libs quatvk-assimp)
    else
      src=$here/main.cpp
      flags=$("$pkg_config" --cflags --libs quatvk)
    fi
    echo "pkg-config --cflags --libs for $name: $flags"
    cmd=("$cxx" -std=c++20 -O2 -Wall -Wextra -Wpedantic -Werror -o "$work/$name" "$src")
    # shellcheck disable=SC2206  # the flags are words, as in $(pkg-config ...) on a command line
    cmd+=($flags)
    echo "+ ${cmd[*]}"
    "${cmd[@]}"
  done
  [ ! -e "$work/consumer_assimp" ] || run_program "$work/consumer_assimp"
  run_program "$work/consumer"
}

case $mode in
  install)
    rm -rf "$prefix"
    cmake --install "$build" --prefix "$prefix" ${config:+--config "$config"}
    echo "installed tree under $prefix:"
    (cd "$prefix" && find . \( -type f -o -type l \) | sed 's|^\./||' | sort)
    # Only the public headers, and every one of them (assimp.hpp with the optional importer only).
    with_assimp=$(find "$prefix" -name libquatvk-assimp.a)
    expected=$( (cd "$source" && find include/quatvk -name '*.hpp' ! -name assimp.hpp; echo include/quatvk/version.hpp
                 [ -z "$with_assimp" ] || echo include/quatvk/assimp.hpp) | sort)
    actual=$(cd "$prefix" && find . \( -name '*.h' -o -name '*.hpp' \) | sed 's|^\./||' | sort)
    diff <(echo "$expected") <(echo "$actual") ||
      fail "installed headers differ from include/quatvk/*.hpp + version.hpp (< expected, > installed)"
    # No shader sources or SPIR-V files: the shaders are compiled into libquatvk.a.
    shader_files=$(find "$prefix" \( -name '*.comp' -o -name '*.glsl' -o -name '*.spv' -o -name '*shaders*' \))
    [ -z "$shader_files" ] || fail "shader files installed: $shader_files"
    libs=$(find "$prefix" \( -name '*.a' -o -name '*.so*' \) ! -name libquatvk-assimp.a)
    if [ "$(wc -l <<<"$libs")" -ne 1 ] || [ "$(basename "$libs")" != libquatvk.a ]; then
      fail "expected libquatvk.a as the only library (and libquatvk-assimp.a), found: $libs"
    fi
    # The runtime library never depends on assimp: no assimp symbol in libquatvk.a.
    ! nm -C "$libs" 2>/dev/null | grep -q 'Assimp::\|aiScene' || fail "libquatvk.a refers to assimp"
    if [ -n "$with_assimp" ]; then
      for f in quatvkAssimpTargets.cmake quatvk-assimp.pc; do
        [ -n "$(find "$prefix" -name "$f")" ] || fail "$f not installed beside libquatvk-assimp.a"
      done
    fi
    members=$(ar t "$libs")
    for comp in "$source"/shaders/*.comp; do
      grep -qx "$(basename "$comp" .comp).spv.cpp.o" <<<"$members" || fail "libquatvk.a lacks $(basename "$comp")"
    done
    for comp in "$source"/bench/shaders/*.comp "$source"/tests/shaders/*.comp; do
      ! grep -qx "$(basename "$comp" .comp).spv.cpp.o" <<<"$members" || fail "libquatvk.a has $(basename "$comp")"
    done
    for f in quatvkConfig.cmake quatvkConfigVersion.cmake quatvkTargets.cmake quatvk.pc; do
      [ -n "$(find "$prefix" -name "$f")" ] || fail "$f not installed"
    done
    # Relocatable: no path of the source, build or install tree written into the package files.
    ! grep -rlF "$source" "$prefix" --include='*.cmake' --include='*.pc' || fail "absolute paths in the files above"
    ;;
  find_package)
    consume_find_package
    ;;
  add_subdirectory)
    # The build folder is kept between runs: rebuilding quatvk is the costly part.
    mkdir -p "$work"
    configure -DQUATVK_CONSUMER_MODE=add_subdirectory -DQUATVK_SOURCE="$source" -DQUATVK_WERROR=ON \
      -DQUATVK_ASSIMP=OFF 2>&1 | tee "$work/configure.log"
    ! grep -q 'CMake \(Warning\|Deprecation\)' "$work/configure.log" || fail "warnings configuring quatvk as a sub-project"
    for option in TOOLS TESTS BENCH; do
      grep -q "^QUATVK_BUILD_$option:BOOL=OFF" "$work/CMakeCache.txt" || fail "QUATVK_BUILD_$option is not OFF in a sub-project"
    done
    build
    # The parent's install installs quatvk with it (QUATVK_INSTALL is ON in a sub-project too).
    rm -rf "$work/prefix"
    cmake --install "$work" --prefix "$work/prefix" ${config:+--config "$config"} >/dev/null
    for f in bin/consumer include/quatvk/engine.hpp include/quatvk/version.hpp; do
      [ -e "$work/prefix/$f" ] || fail "the parent's install lacks $f"
    done
    [ -n "$(find "$work/prefix" -name libquatvk.a)" ] || fail "the parent's install lacks libquatvk.a"
    [ ! -e "$work/prefix/bin/quatvk" ] || fail "the quatvk program is installed though QUATVK_BUILD_TOOLS is OFF"
    [ -z "$(find "$work/prefix" -name '*assimp*')" ] || fail "the importer is installed though QUATVK_ASSIMP is OFF"
    # The package without the importer, through the other two routes as well. (Run in a
    # subshell: run_program exits where there is no Vulkan device.)
    tree=$work/prefix
    (prefix=$tree work=$work/without-assimp-find_package consume_find_package)
    [ -z "$pkg_config" ] || (prefix=$tree work=$work/without-assimp-pkg-config consume_pkg_config)
    run_program "$work/consumer"
    ;;
  pkg-config)
    consume_pkg_config
    ;;
  *)
    fail "unknown mode '$mode'"
    ;;
esac
