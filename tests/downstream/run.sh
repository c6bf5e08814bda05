#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The CMake package end to end (issue 14 item 1). Exits non-zero on the first failure.
#   1. installs acs into a scratch prefix (cmake --install) and checks what was installed:
#      the package files, the core's headers without include/acs/task, a libacs_core.a with
#      machine code and no GCC LTO bytecode, no source, build or prefix path in the package;
#   2. builds the downstream project tests/downstream against it with g++ and with clang++
#      (find_package(acs) from the prefix; all installed headers compiled, needing nothing
#      that is not installed) and runs it: one Controller::step of Example 1 against
#      tests/target/vectors.inc, and the same with a perturbed gain, which must be reported
#      as a mismatch;
#   3. checks that find_package refuses a version the package does not satisfy, and the
#      component idl: used when installed (a DDS build), refused when not;
#   4. consumes the source tree through add_subdirectory (tests/downstream/subdir): the
#      parent's CMAKE_BUILD_TYPE is left alone and only acs_core is defined; builds and runs.
# Usage: tests/downstream/run.sh [BUILD_DIR]
#   BUILD_DIR  a built acs build tree to install (the ctest downstream_package passes its own
#              build); without it, the core alone is configured and built in the scratch
#              directory (about a minute at -j1).
# Environment: ACS_DOWNSTREAM_WORK  scratch directory (default: a new temporary directory,
#              removed at the end); JOBS (default nproc); CLANGXX (default clang++-14).
# Installs what is missing (tests/install-deps.sh: apt-get, sudo when not root; it names the
# packages before it installs them): build-essential, cmake, libeigen3-dev, clang-14.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
jobs=${JOBS:-$(nproc)}
clangxx=${CLANGXX:-clang++-14}
build_arg=${1:-}

"$root/tests/install-deps.sh" build-essential cmake libeigen3-dev clang-14

if [ -n "${ACS_DOWNSTREAM_WORK:-}" ]; then
  work=$ACS_DOWNSTREAM_WORK
  mkdir -p "$work"
  # Results of an earlier run must not pass this one (acs-build is kept: incremental).
  rm -rf "$work/prefix" "$work/gxx" "$work/clang" "$work/version" "$work/idl" "$work/subdir"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
prefix=$work/prefix
start=$SECONDS
t0=$SECONDS

say() { printf 'downstream: %s\n' "$*"; }
fail() { printf 'downstream: FAIL: %s\n' "$*" >&2; exit 1; }
lap() { say "$1 ($((SECONDS - t0)) s)"; t0=$SECONDS; }

# ---------------------------------------------------------------- 1. install
if [ -n "$build_arg" ]; then
  build=$(cd "$build_arg" && pwd)
  say "installing the build tree $build"
else
  build=$work/acs-build
  say "configuring and building the core alone in $build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DACS_BUILD_TESTS=OFF -DACS_BUILD_SIM=OFF -DACS_BUILD_BENCH=OFF -DACS_BUILD_TASK=OFF \
    -DACS_WITH_DDS=OFF -DACS_BUILD_TARGET_TESTS=OFF >"$work/acs-configure.log"
  cmake --build "$build" -j "$jobs" >"$work/acs-build.log"
fi
cmake --install "$build" --prefix "$prefix" | tee "$work/install.log"
lap "installed into $prefix"

# The library directory is lib, or lib/<multiarch> for a build configured with the prefix /usr.
config=$(find "$prefix" -name acsConfig.cmake -path '*/cmake/acs/*' | head -n 1)
[ -n "$config" ] || fail "no acsConfig.cmake installed under $prefix"
cmakedir=$(dirname "$config")
libdir=$(dirname "$(dirname "$cmakedir")")
archive=$libdir/libacs_core.a
for f in "$cmakedir/acsConfigVersion.cmake" "$cmakedir/acsCoreTargets.cmake" "$archive" \
         "$prefix/include/acs/controller.hpp" "$prefix/include/acs/types.hpp"; do
  [ -f "$f" ] || fail "not installed: $f"
done
[ ! -e "$prefix/include/acs/task" ] || fail "include/acs/task installed (the task is not exported)"
# (Listings to files first: with pipefail, grep -q closing the pipe early fails the pipe.)
readelf -S --wide "$archive" >"$work/archive-sections.txt"
nm --defined-only "$archive" >"$work/archive-symbols.txt" 2>/dev/null
if grep -q '\.gnu\.lto_' "$work/archive-sections.txt"; then
  fail "$archive holds GCC LTO bytecode (.gnu.lto_* sections)"
fi
grep -q ' T _ZN3acs10Controller4step' "$work/archive-symbols.txt" ||
  fail "$archive has no machine code for acs::Controller::step"
for p in "$root" "$build" "$prefix"; do
  if grep -rlF -- "$p" "$cmakedir" "$prefix/include"; then
    fail "the package names $p (files above): it must be relocatable"
  fi
done
say "installed package: files present, no include/acs/task, archive without LTO bytecode, relocatable"

# ---------------------------------------------------------------- 2. consumer, g++ and clang++
consumer() {  # consumer <dir> <c++ compiler> <expected CMAKE_CXX_COMPILER_ID> [cmake args...]
  local dir=$1 cxx=$2 id=$3
  shift 3
  cmake -S "$root/tests/downstream" -B "$dir" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" "$@" >"$dir.configure.log" ||
    { cat "$dir.configure.log"; fail "configure of the consumer with $cxx"; }
  grep -qx "acs_DIR:PATH=$cmakedir" "$dir/CMakeCache.txt" ||
    fail "the consumer found acs elsewhere: $(grep '^acs_DIR' "$dir/CMakeCache.txt")"
  grep -q "The CXX compiler identification is $id " "$dir.configure.log" ||
    fail "the consumer's compiler is not $id"
  cmake --build "$dir" -j "$jobs" >"$dir.build.log" 2>&1 ||
    { cat "$dir.build.log"; fail "build of the consumer with $cxx"; }
}

run_consumer() {  # run_consumer <dir> <label>
  "$1/acs_downstream" || fail "$2: Controller::step does not give the pinned torque"
  "$1/acs_downstream" --perturb || fail "$2: a perturbed gain was not detected"
}

consumer "$work/gxx" g++ GNU
run_consumer "$work/gxx" g++
lap "g++ consumer built against the installed package and run"

consumer "$work/clang" "$clangxx" Clang
run_consumer "$work/clang" "$clangxx"
lap "$clangxx consumer built against the installed package and run"

# ---------------------------------------------------------------- 3. version and components
if cmake -S "$root/tests/downstream" -B "$work/version" -DCMAKE_PREFIX_PATH="$prefix" \
     -DACS_DOWNSTREAM_VERSION=9.9 -DACS_DOWNSTREAM_HEADERS=off >"$work/version.log" 2>&1; then
  fail "find_package(acs 9.9) succeeded against acs $(grep -o 'acs [0-9.]* from' "$work/version.log")"
fi
grep -q 'with requested version "9.9"' "$work/version.log" ||
  { cat "$work/version.log"; fail "find_package(acs 9.9) failed for another reason than the version"; }
say "find_package(acs 9.9) refused (acsConfigVersion.cmake)"

if [ -f "$cmakedir/acsIdlTargets.cmake" ]; then
  consumer "$work/idl" g++ GNU -DACS_DOWNSTREAM_IDL=ON -DACS_DOWNSTREAM_HEADERS=off
  "$work/idl/acs_downstream_idl" || fail "acs::idl: wrong ControllerHealth descriptor"
  say "component idl used (acs.h and the type descriptors)"
else
  if cmake -S "$root/tests/downstream" -B "$work/idl" -DCMAKE_PREFIX_PATH="$prefix" \
       -DACS_DOWNSTREAM_IDL=ON -DACS_DOWNSTREAM_HEADERS=off >"$work/idl.log" 2>&1; then
    fail "find_package(acs COMPONENTS idl) succeeded against a package without DDS"
  fi
  grep -q 'it has no component idl' "$work/idl.log" ||
    { cat "$work/idl.log"; fail "find_package(acs COMPONENTS idl) failed for another reason"; }
  say "component idl refused (this package was built without DDS)"
fi
lap "version and component checks"

# ---------------------------------------------------------------- 4. add_subdirectory
cmake -S "$root/tests/downstream/subdir" -B "$work/subdir" -DCMAKE_CXX_COMPILER=g++ \
  -DACS_SOURCE_DIR="$root" >"$work/subdir.configure.log" 2>&1 ||
  { cat "$work/subdir.configure.log"; fail "configure of the add_subdirectory consumer"; }
grep 'CMAKE_BUILD_TYPE unchanged\|acs as a subproject' "$work/subdir.configure.log"
cmake --build "$work/subdir" -j "$jobs" >"$work/subdir.build.log" 2>&1 ||
  { cat "$work/subdir.build.log"; fail "build of the add_subdirectory consumer"; }
built=$(sed -n 's/.*Built target \([A-Za-z0-9_]*\).*/\1/p' "$work/subdir.build.log" | sort | tr '\n' ' ')
[ "$built" = "acs_core acs_downstream " ] ||
  fail "add_subdirectory: built [$built], expected the core and the consumer only"
say "add_subdirectory: built $built"
"$work/subdir/acs_downstream" || fail "add_subdirectory: Controller::step does not give the pinned torque"
lap "add_subdirectory consumer built (core only) and run"

say "OK in $((SECONDS - start)) s"
