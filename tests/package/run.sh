#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian packages end to end (issue 14 item 2; cmake/AcsCPack.cmake). Exits non-zero on
# the first failed check; every check prints what it measured.
#   amd64 (BUILD_DIR, a built native build tree):
#     1. cpack -G DEB → acs-task, acs-sim, libacs-dev; checks names, version, architecture,
#        the Depends lines (every shared library the programs link, Cyclone DDS's
#        libddsc0debian included, is declared by the package dpkg -S says owns it; the
#        explicit ones), conffiles, maintainer scripts and contents (dpkg-deb -I/-c);
#     2. the dependency is enforced: dpkg -i acs-task into an empty scratch root (its own
#        database) fails at configuration naming libddsc0debian — the system is untouched;
#     3. apt-get install -y ./acs-task_*.deb ./acs-sim_*.deb ./libacs-dev_*.deb (root, or
#        sudo); dpkg -L, the conffiles and their checksums, the system user acs, the unit not
#        enabled, the man pages; acs_task --config /etc/acs/acs.toml --check-config and the
#        programs' --version; systemd-analyze verify and security --offline on the unit; a
#        CMake consumer of libacs-dev (find_package(acs COMPONENTS idl) from /usr, links
#        acs::core, acs::version, acs::idl) built and run;
#     4. Example 1 flown between the INSTALLED programs from a scratch directory, no
#        repository path: /usr/bin/acs_task --lockstep (as the user acs) with
#        /etc/acs/acs.toml against /usr/bin/acs_sim --scenario
#        /usr/share/acs/scenarios/example1.toml, over the installed /etc/acs/cyclonedds.xml
#        pointed at loopback through its parameters (ACS_DDS_INTERFACE=lo, ...) on a DDS
#        domain and a Cyclone discovery tag of its own; final Ψ < 0.1°, every sample
#        answered;
#     5. apt-get purge: nothing left in /usr/bin, /etc/acs, /etc/default, /lib/systemd,
#        /usr/share/acs, /usr/include/acs, /usr/lib/cmake/acs (the user acs stays, by design).
#   arm64 (AARCH64_BUILD_DIR, a built aarch64 preset tree): cpack there; dpkg-deb -I/-c:
#     Architecture arm64, the contents, the Depends line (arm64 libraries through Debian
#     multiarch, libddsc0debian named); acs_task --version and --check-config from the
#     extracted package (dpkg-deb -x) under qemu-aarch64 -L /.
# Usage: tests/package/run.sh [BUILD_DIR] [AARCH64_BUILD_DIR]
#   BUILD_DIR          default build; "-" skips the amd64 part
#   AARCH64_BUILD_DIR  optional; the arm64 part runs only when it is given
# Needs: cmake (cpack), dpkg-dev (dpkg-shlibdeps), file, binutils, g++, python3, apt-get,
# util-linux (flock, setpriv); qemu-user for the
# arm64 part; systemd (systemd-analyze) for the unit checks, skipped with a message without.
# It installs and purges system packages: it refuses to run when acs-task, acs-sim or
# libacs-dev is already installed (ACS_PACKAGE_REPLACE=1 replaces them, and purges them at
# the end), and holds a lock (/tmp/acs-package-test.lock) so two runs do not interleave.
# Environment: ACS_PACKAGE_WORK scratch directory (default: a new one, removed at the end).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build_arg=${1:-$root/build}
arm_arg=${2:-}

t_start=$SECONDS
t_lap=$SECONDS
say() { printf 'package: %s\n' "$*"; }
fail() { printf 'package: FAIL: %s\n' "$*" >&2; exit 1; }
lap() { say "$1 ($((SECONDS - t_lap)) s)"; t_lap=$SECONDS; }
# need_tool TOOL HINT
need_tool() { command -v "$1" >/dev/null 2>&1 || fail "$1 not found ($2)"; }

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || fail "not root and no sudo: the test installs packages"
  sudo_cmd=(sudo)
fi
need_tool cpack "cmake"
need_tool dpkg-deb "dpkg"
need_tool dpkg-shlibdeps "apt-get install dpkg-dev"
need_tool file "apt-get install file: CPack finds the ELF files with it"
need_tool python3 "apt-get install python3: reads summary.json"
need_tool readelf "apt-get install binutils"

if [ -n "${ACS_PACKAGE_WORK:-}" ]; then
  work=$ACS_PACKAGE_WORK
  rm -rf "$work"
  mkdir -p "$work"
else
  work=$(mktemp -d)
fi
installed_by_us=0
task_pid=""
fly=""
cleanup() {
  local rc=$?
  if [ -n "$task_pid" ] && kill -0 "$task_pid" 2>/dev/null; then
    kill -TERM "$task_pid" 2>/dev/null || true
    sleep 1
    kill -KILL "$task_pid" 2>/dev/null || true
  fi
  if [ "$installed_by_us" -eq 1 ]; then
    say "cleanup: purging the packages this run installed"
    "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive \
      apt-get purge -y -q acs-task acs-sim libacs-dev >/dev/null 2>&1 || true
  fi
  [ -n "$fly" ] && rm -rf "$fly"
  [ -z "${ACS_PACKAGE_WORK:-}" ] && rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT

# cpack_version BUILD: the Debian version CPack gives the packages, <project version>-<revision>
# (CPackConfig.cmake).
cpack_version() {
  local v r
  v=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$1/CPackConfig.cmake")
  r=$(sed -n 's/^set(CPACK_DEBIAN_PACKAGE_RELEASE "\(.*\)")$/\1/p' "$1/CPackConfig.cmake")
  [ -n "$v" ] && [ -n "$r" ] && echo "$v-$r"
}

# run_cpack BUILD OUTDIR: cpack -G DEB of the build into OUTDIR.
run_cpack() {
  local b=$1 out=$2
  [ -f "$b/CPackConfig.cmake" ] ||
    fail "$b/CPackConfig.cmake missing: not a configured acs build with ACS_INSTALL=ON"
  mkdir -p "$out"
  if ! cpack -G DEB --config "$b/CPackConfig.cmake" -B "$out" >"$out/cpack.log" 2>&1; then
    cat "$out/cpack.log" >&2
    fail "cpack -G DEB in $b"
  fi
  grep -i 'warning' "$out/cpack.log" | grep -v 'binaries to analyze should already be installed' \
    | sed 's/^/package: cpack: /' || true
}

# deb_field DEB FIELD
deb_field() { dpkg-deb -f "$1" "$2"; }

# owner PATH: the package that owns the file (dpkg -S), trying the path as given, resolved, and
# across the merged /usr (dpkg may know /lib/x86_64-linux-gnu/libc.so.6 only). Empty if none.
owner() {
  local p cand real
  real=$(readlink -f "$1")
  for cand in "$1" "$real" "${real#/usr}" "/usr$1"; do
    p=$(dpkg -S "$cand" 2>/dev/null | sed -n '1s/:.*//p') || true
    if [ -n "$p" ]; then
      echo "$p"
      return 0
    fi
  done
}

# direct_libs EXE: "soname path" for each library the program itself needs (its DT_NEEDED,
# as dpkg-shlibdeps reads them; a library's own dependencies are its package's business),
# the path as the loader resolves it (ldd), or empty when it is not found.
direct_libs() {
  local exe=$1 so
  ldd "$exe" | awk '$2 == "=>" { print $1, ($3 ~ /^\//) ? $3 : "" }' >"$work/ldd.txt"
  readelf -d "$exe" | sed -n 's/.*(NEEDED).*Shared library: \[\(.*\)\]/\1/p' >"$work/needed.txt"
  [ -s "$work/needed.txt" ] || fail "readelf -d $exe: no NEEDED entry"
  while read -r so; do
    case "$so" in ld-linux*) continue ;; esac
    awk -v so="$so" '$1 == so { print; found = 1 } END { if (!found) print so }' "$work/ldd.txt"
  done <"$work/needed.txt"
}

# check_depends_cover DEB EXE...: every shared library the executables link directly (then
# the package dpkg -S names as its owner) is in the package's Depends.
check_depends_cover() {
  local deb=$1 depends names exe lib path pkg
  shift
  depends=$(deb_field "$deb" Depends)
  names=$(printf '%s\n' "$depends" | tr ',|' '\n\n' | sed 's/^ *//' | cut -d' ' -f1)
  for exe in "$@"; do
    direct_libs "$exe" >"$work/direct.txt"  # in this shell: its fail ends the test
    while read -r lib path; do
      [ -n "$path" ] || fail "ldd $exe: $lib not found"
      pkg=$(owner "$path")
      [ -n "$pkg" ] || fail "no Debian package owns $path ($lib, needed by $exe)"
      if ! grep -qx -- "$pkg" <<<"$names"; then
        fail "$(basename "$deb"): Depends [$depends] lacks $pkg, which provides $lib for $(basename "$exe")"
      fi
    done <"$work/direct.txt"
  done
  say "$(basename "$deb"): Depends covers every library of $(for e in "$@"; do basename "$e"; done | tr '\n' ' ')"
}

# check_contents DEB PATH...: the package holds each path (dpkg-deb -c, ./ stripped).
check_contents() {
  local deb=$1 p
  shift
  dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/contents.txt"
  for p in "$@"; do
    grep -qx -- "$p" "$work/contents.txt" || fail "$(basename "$deb") does not contain $p"
  done
  say "$(basename "$deb"): $(grep -vc '/$' "$work/contents.txt") files, the $# expected among them"
}

# ---------------------------------------------------------------------------- amd64
host_part() {
  local build ver debver arch task_deb sim_deb dev_deb
  build=$(cd "$build_arg" 2>/dev/null && pwd) || fail "no build directory $build_arg"
  for exe in src/task/acs_task sim/app/acs_sim; do
    [ -x "$build/$exe" ] || fail "$build/$exe is not built (cmake --build $build first)"
  done
  debver=$(cpack_version "$build") ||
    fail "no CPACK_PACKAGE_VERSION/CPACK_DEBIAN_PACKAGE_RELEASE in $build/CPackConfig.cmake"
  ver=${debver%-*}
  arch=$(dpkg --print-architecture)
  say "amd64 part: build $build, version $debver, architecture $arch, scratch $work"

  # Shared system state: one run at a time.
  exec 9>/tmp/acs-package-test.lock
  if ! flock -w 600 9; then
    fail "another tests/package/run.sh holds /tmp/acs-package-test.lock"
  fi
  local p st already=()
  for p in acs-task acs-sim libacs-dev; do
    st=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null) || true
    if [ -n "$st" ] && [[ $st != *not-installed ]]; then
      already+=("$p ($st)")
    fi
  done
  if [ ${#already[@]} -gt 0 ] && [ "${ACS_PACKAGE_REPLACE:-0}" != 1 ]; then
    fail "already installed: ${already[*]} (purge them first, or ACS_PACKAGE_REPLACE=1)"
  fi

  # ------------------------------------------------------------ 1. cpack, the .deb files
  run_cpack "$build" "$work/deb-amd64"
  task_deb=$work/deb-amd64/acs-task_${debver}_${arch}.deb
  sim_deb=$work/deb-amd64/acs-sim_${debver}_${arch}.deb
  dev_deb=$work/deb-amd64/libacs-dev_${debver}_${arch}.deb
  for d in "$task_deb" "$sim_deb" "$dev_deb"; do
    [ -f "$d" ] || fail "cpack did not write $(basename "$d") (got: $(ls "$work/deb-amd64"))"
  done
  lap "cpack -G DEB: $(cd "$work/deb-amd64" && ls -- *.deb | tr '\n' ' ')"

  for d in "$task_deb" "$sim_deb" "$dev_deb"; do
    [ "$(deb_field "$d" Architecture)" = "$arch" ] ||
      fail "$(basename "$d"): Architecture $(deb_field "$d" Architecture), expected $arch"
    [ "$(deb_field "$d" Version)" = "$debver" ] ||
      fail "$(basename "$d"): Version $(deb_field "$d" Version), expected $debver"
    say "$(basename "$d"): Depends: $(deb_field "$d" Depends)"
  done
  # The Cyclone DDS runtime, by the package that owns libddsc.so on this system.
  local ddsc ddsc_pkg
  ddsc=$(ldd "$build/src/task/acs_task" | awk '/libddsc/ {print $3}')
  [ -n "$ddsc" ] || fail "acs_task does not link libddsc (ldd)"
  ddsc_pkg=$(owner "$ddsc")
  [ -n "$ddsc_pkg" ] || fail "no Debian package owns $ddsc"
  for d in "$task_deb" "$sim_deb"; do
    deb_field "$d" Depends | grep -qE "(^|, )$ddsc_pkg( |,|$)" ||
      fail "$(basename "$d"): Depends does not name $ddsc_pkg (owner of $ddsc)"
  done
  say "libddsc: $ddsc from $ddsc_pkg, named in the Depends of acs-task and acs-sim"
  local task_exes=("$build/src/task/acs_task")
  [ -x "$build/src/ctl/acs_ctl" ] && task_exes+=("$build/src/ctl/acs_ctl")
  check_depends_cover "$task_deb" "${task_exes[@]}"
  check_depends_cover "$sim_deb" "$build/sim/app/acs_sim"
  deb_field "$task_deb" Depends | grep -q 'adduser | systemd-sysusers' ||
    fail "acs-task: Depends lacks 'adduser | systemd-sysusers' (the postinst creates the user)"
  for dep in libeigen3-dev cyclonedds-dev; do
    deb_field "$dev_deb" Depends | grep -qE "(^|, )$dep( |,|$)" ||
      fail "libacs-dev: Depends [$(deb_field "$dev_deb" Depends)] lacks $dep"
  done

  grep -q '^ACS_MAN_PAGES:BOOL=ON' "$build/CMakeCache.txt" ||
    fail "$build was configured without man pages (ACS_MAN_PAGES is not ON: help2man was missing?): apt-get install help2man, then cmake -DACS_MAN_PAGES=ON $build"
  local task_files=(/usr/bin/acs_task /etc/acs/acs.toml /etc/acs/cyclonedds.xml
    /etc/default/acs-task /lib/systemd/system/acs-task.service /usr/lib/sysusers.d/acs.conf
    /usr/share/man/man1/acs_task.1.gz /usr/share/doc/acs-task/copyright)
  if [ -x "$build/src/ctl/acs_ctl" ]; then
    task_files+=(/usr/bin/acs_ctl /usr/share/man/man1/acs_ctl.1.gz)
  fi
  local sim_files=(/usr/bin/acs_sim /usr/share/acs/scenarios/example1.toml /usr/share/acs/acs.toml
    /usr/share/man/man1/acs_sim.1.gz /usr/share/doc/acs-sim/copyright)
  local dev_files=(/usr/include/acs/controller.hpp /usr/include/acs/version.hpp
    /usr/include/acs/idl/acs.h /usr/lib/libacs_core.a /usr/lib/libacs_idl.a
    /usr/lib/libacs_version.a /usr/lib/cmake/acs/acsConfig.cmake
    /usr/lib/cmake/acs/acsConfigVersion.cmake /usr/share/doc/libacs-dev/copyright)
  check_contents "$task_deb" "${task_files[@]}"
  check_contents "$sim_deb" "${sim_files[@]}"
  check_contents "$dev_deb" "${dev_files[@]}"
  dpkg-deb -c "$dev_deb" >"$work/dev-contents.txt"
  if grep -q '/include/acs/task/' "$work/dev-contents.txt"; then
    fail "libacs-dev ships include/acs/task (the task's internals are not exported)"
  fi
  # Every scenario in acs-sim finds its controller configuration in acs-sim: resolved from
  # the scenario's directory, as sim/scenario does.
  local s c n=0 simx=$work/sim-root
  mkdir -p "$simx"
  dpkg-deb -x "$sim_deb" "$simx"
  for s in "$simx"/usr/share/acs/scenarios/*.toml; do
    [ -f "$s" ] || fail "acs-sim ships no scenario"
    c=$(sed -n 's/^[ \t]*controller_config[ \t]*=[ \t]*"\([^"]*\)".*/\1/p' "$s")
    [ -n "$c" ] || fail "acs-sim: $(basename "$s") names no controller_config"
    [ -f "$(dirname "$s")/$c" ] ||
      fail "acs-sim: $(basename "$s") names $c, which the package does not ship there"
    n=$((n + 1))
  done
  say "acs-sim: $n scenarios, each with its controller configuration where it points"

  dpkg-deb --ctrl-tarfile "$task_deb" | tar -xf - -C "$work" ./conffiles ./postinst ./prerm ./postrm
  printf '/etc/acs/acs.toml\n/etc/acs/cyclonedds.xml\n/etc/default/acs-task\n' >"$work/conffiles.expected"
  diff -u "$work/conffiles.expected" "$work/conffiles" >&2 ||
    fail "acs-task: the conffiles list differs from the expected one (above)"
  for sc in postinst prerm postrm; do
    sh -n "$work/$sc" || fail "acs-task: $sc is not valid sh"
    if grep -nE 'deb-systemd-invoke +(start|restart)|systemctl .*(start|restart|enable)' "$work/$sc" |
       grep -v -- '--now\|^[0-9]*: *#\|^[0-9]*: *"\|echo'; then
      fail "acs-task: $sc starts or enables the service (above; it must be started deliberately)"
    fi
  done
  say "acs-task: conffiles $(tr '\n' ' ' <"$work/conffiles"); maintainer scripts valid, no start/enable"

  # ------------------------------------------------------------ 2. the dependency is enforced
  local empty=$work/empty-root
  mkdir -p "$empty/var/lib/dpkg/info" "$empty/var/lib/dpkg/updates" "$empty/var/lib/dpkg/triggers"
  : >"$empty/var/lib/dpkg/status"
  : >"$empty/var/lib/dpkg/available"
  if dpkg --root="$empty" --log="$work/empty-dpkg.log" -i "$task_deb" >"$work/empty.log" 2>&1; then
    fail "dpkg -i acs-task into an empty root succeeded: its dependencies are not enforced"
  fi
  grep -q "acs-task depends on $ddsc_pkg" "$work/empty.log" ||
    { cat "$work/empty.log" >&2; fail "dpkg -i acs-task without $ddsc_pkg failed for another reason"; }
  say "dpkg -i acs-task on a system without its dependencies: refused, '$(grep -m1 "depends on $ddsc_pkg" "$work/empty.log" | sed 's/^ *//')'"
  lap "package metadata checked"

  # ------------------------------------------------------------ 3. install
  installed_by_us=1
  (cd "$work/deb-amd64" &&
   "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
     "./$(basename "$task_deb")" "./$(basename "$sim_deb")" "./$(basename "$dev_deb")") \
     >"$work/apt-install.log" 2>&1 ||
    { cat "$work/apt-install.log" >&2; fail "apt-get install of the three packages"; }
  grep -E '^(Setting up|acs-task:)' "$work/apt-install.log" | sed 's/^/package: apt: /' || true
  lap "apt-get install ./acs-task ./acs-sim ./libacs-dev"

  for p in acs-task acs-sim libacs-dev; do
    [ "$(dpkg-query -W -f='${Status} ${Version}' "$p")" = "install ok installed $debver" ] ||
      fail "$p: dpkg status '$(dpkg-query -W -f='${Status} ${Version}' "$p")'"
  done
  # Paths a dpkg path-exclude drops (minimal images exclude /usr/share/man and /usr/share/doc)
  # are checked in the .deb above, not on disk.
  local excludes
  excludes=$(cat /etc/dpkg/dpkg.cfg /etc/dpkg/dpkg.cfg.d/* 2>/dev/null | sed -n 's/^path-exclude[= ]*//p')
  excluded() {
    local pat
    for pat in $excludes; do
      # shellcheck disable=SC2053
      [[ $1 == $pat ]] && return 0
    done
    return 1
  }
  local f list
  for p in acs-task acs-sim libacs-dev; do
    case "$p" in
      acs-task) list=("${task_files[@]}") ;;
      acs-sim) list=("${sim_files[@]}") ;;
      libacs-dev) list=("${dev_files[@]}") ;;
    esac
    dpkg -L "$p" >"$work/dpkg-L.txt"
    for f in "${list[@]}"; do
      if excluded "$f"; then
        say "$p: $f excluded by a dpkg path-exclude here: not checked on disk"
        continue
      fi
      grep -qx -- "$f" "$work/dpkg-L.txt" || fail "dpkg -L $p does not list $f"
      [ -f "$f" ] || fail "$p: $f listed but not on disk"
    done
    say "dpkg -L $p: $(wc -l <"$work/dpkg-L.txt") entries, the ${#list[@]} expected present"
  done
  # The conffiles, registered with their checksums, unmodified.
  dpkg-query -W -f='${Conffiles}\n' acs-task | sed '/^ *$/d' >"$work/conffiles.installed"
  [ "$(wc -l <"$work/conffiles.installed")" -eq 3 ] ||
    fail "acs-task: dpkg registered $(wc -l <"$work/conffiles.installed") conffiles, expected 3"
  local cf sum
  while read -r cf sum _; do
    [ "$(md5sum "$cf" | cut -d' ' -f1)" = "$sum" ] || fail "conffile $cf differs from its registered md5 $sum"
  done <"$work/conffiles.installed"
  say "conffiles registered: $(awk '{print $1}' "$work/conffiles.installed" | tr '\n' ' ')"
  cmp -s /etc/acs/acs.toml "$root/config/acs.toml" || fail "/etc/acs/acs.toml is not config/acs.toml"
  cmp -s /etc/acs/cyclonedds.xml "$root/config/cyclonedds-board-unicast.xml" ||
    fail "/etc/acs/cyclonedds.xml is not config/cyclonedds-board-unicast.xml"

  # The system user.
  local pw uid shell
  pw=$(getent passwd acs) || fail "the system user acs does not exist after install"
  uid=$(cut -d: -f3 <<<"$pw")
  shell=$(cut -d: -f7 <<<"$pw")
  [ "$uid" -lt 1000 ] || fail "user acs has uid $uid: not a system user"
  case "$shell" in */nologin | */false) ;; *) fail "user acs has the login shell $shell" ;; esac
  getent group acs >/dev/null || fail "the group acs does not exist"
  say "user: $pw"

  # Not enabled, not started.
  if ls /etc/systemd/system/*.wants/acs-task.service >/dev/null 2>&1; then
    fail "acs-task.service was enabled by the install: $(ls /etc/systemd/system/*.wants/acs-task.service)"
  fi
  if command -v systemctl >/dev/null 2>&1; then
    local en
    en=$(systemctl is-enabled acs-task.service 2>/dev/null || true)
    [ "$en" = "disabled" ] || fail "systemctl is-enabled acs-task.service: '$en', expected disabled"
    say "acs-task.service: $en (not enabled by the install)"
  fi

  # The programs.
  /usr/bin/acs_task --config /etc/acs/acs.toml --check-config >"$work/check.log" 2>&1 ||
    { cat "$work/check.log" >&2; fail "acs_task --config /etc/acs/acs.toml --check-config"; }
  say "acs_task --config /etc/acs/acs.toml --check-config: $(tail -n 1 "$work/check.log")"
  check_version() {  # check_version PROGRAM RUNNER...: when --help mentions --version
    local prog=$1 out help
    shift
    help=$("$@" "$prog" --help 2>&1) || true
    if [[ $help != *--version* ]]; then
      say "$(basename "$prog") --version: not offered by its --help (yet): skipped"
      return 0
    fi
    out=$("$@" "$prog" --version) || fail "$(basename "$prog") --version exited non-zero"
    case "$out" in
      "$(basename "$prog") $ver" | "$(basename "$prog") $ver ("*) say "$(basename "$prog") --version: $out" ;;
      *) fail "$(basename "$prog") --version printed '$out', expected '$(basename "$prog") $ver [(git ...)]'" ;;
    esac
  }
  check_version /usr/bin/acs_task
  check_version /usr/bin/acs_sim
  [ -x /usr/bin/acs_ctl ] && check_version /usr/bin/acs_ctl
  # acs_sim has --version (sim/app/options.cpp): it must not be skipped.
  out=$(/usr/bin/acs_sim --version) || fail "acs_sim --version exited non-zero"
  [[ $out == "acs_sim $ver" || $out == "acs_sim $ver ("* ]] || fail "acs_sim --version printed '$out'"
  for m in acs_task acs_sim; do
    f=/usr/share/man/man1/$m.1.gz
    excluded "$f" && continue
    zcat "$f" >"$work/man.txt" || fail "$f: not gzip"
    grep -q "^\.TH ${m^^} \"1\"" "$work/man.txt" || fail "$f is not a section-1 man page of $m"
  done
  say "man pages: $(ls /usr/share/man/man1/acs_*.1.gz 2>/dev/null | tr '\n' ' ')"

  # The unit.
  if command -v systemd-analyze >/dev/null 2>&1; then
    local man_opt=--man=yes
    if ! command -v man >/dev/null 2>&1 || excluded /usr/share/man/man1/acs_task.1.gz; then
      man_opt=--man=no  # Documentation=man:acs_task(1) cannot be looked up here
    fi
    if ! systemd-analyze verify "$man_opt" /lib/systemd/system/acs-task.service >"$work/verify.log" 2>&1 ||
       grep -q 'acs-task' "$work/verify.log"; then
      cat "$work/verify.log" >&2
      fail "systemd-analyze verify /lib/systemd/system/acs-task.service"
    fi
    say "systemd-analyze verify $man_opt /lib/systemd/system/acs-task.service: passed$( [ -s "$work/verify.log" ] && printf ' (other units: %s lines)' "$(wc -l <"$work/verify.log")")"
    # Hardening: the exposure level stays low (3.0 of 10 at most; it was 1.7 with systemd 252).
    if systemd-analyze security --offline=yes --threshold=30 /lib/systemd/system/acs-task.service \
         >"$work/security.log" 2>&1; then
      say "systemd-analyze security: $(grep -o 'Overall exposure level.*' "$work/security.log")"
    else
      grep -E '✗|Overall' "$work/security.log" >&2 || cat "$work/security.log" >&2
      fail "systemd-analyze security: exposure above 3.0 (hardening lost?)"
    fi
    # What the unit promises.
    local key
    for key in Type=notify NotifyAccess=main WatchdogSec=2s \
               'ExecStart=/usr/bin/acs_task --config /etc/acs/acs.toml' \
               'Environment=CYCLONEDDS_URI=file:///etc/acs/cyclonedds.xml' \
               'EnvironmentFile=-/etc/default/acs-task' User=acs Restart=on-failure \
               NoNewPrivileges=yes ProtectSystem=strict; do
      grep -qxF -- "$key" /lib/systemd/system/acs-task.service ||
        fail "acs-task.service lacks the line $key"
    done
    say "acs-task.service: Type=notify, watchdog 2 s, User=acs, Restart=on-failure, hardened"
  else
    say "systemd-analyze not found: the unit checks are skipped"
  fi
  lap "installed packages checked"

  # libacs-dev: a consumer finds the package in /usr by itself (no CMAKE_PREFIX_PATH), with
  # the component idl, and links acs::core, acs::version and acs::idl from the packaged
  # archives (cpack strips: they must still link).
  consumer_check "$ver"
  lap "libacs-dev: find_package(acs) from /usr, a consumer built and run"

  # ------------------------------------------------------------ 4. Example 1, installed
  fly_example1
  lap "Example 1 flown between the installed acs_task and acs_sim"

  # ------------------------------------------------------------ 5. purge
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get purge -y -q acs-task acs-sim libacs-dev \
    >"$work/apt-purge.log" 2>&1 || { cat "$work/apt-purge.log" >&2; fail "apt-get purge"; }
  installed_by_us=0
  for p in acs-task acs-sim libacs-dev; do
    if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -qv 'not-installed'; then
      fail "$p still known to dpkg after purge: $(dpkg-query -W -f='${Status}' "$p")"
    fi
  done
  local left=()
  for f in /usr/bin/acs_task /usr/bin/acs_ctl /usr/bin/acs_sim /etc/acs /etc/default/acs-task \
           /lib/systemd/system/acs-task.service /usr/lib/sysusers.d/acs.conf /usr/share/acs \
           /usr/include/acs /usr/lib/cmake/acs /usr/lib/libacs_core.a /usr/share/doc/acs-task \
           /usr/share/man/man1/acs_task.1.gz /usr/share/man/man1/acs_sim.1.gz; do
    [ -e "$f" ] && left+=("$f")
  done
  ls /etc/systemd/system/*.wants/acs-task.service >/dev/null 2>&1 &&
    left+=(/etc/systemd/system/*.wants/acs-task.service)
  [ ${#left[@]} -eq 0 ] || fail "left after purge: ${left[*]}"
  say "purged: nothing left in /usr/bin, /etc/acs, /etc/default, /lib/systemd/system, /usr/share/acs, /usr/include/acs, /usr/lib/cmake/acs$(getent passwd acs >/dev/null && echo ' (the system user acs is kept, Debian practice)')"
  lap "apt-get purge"
}

consumer_check() {
  local ver=$1 mm c=$work/consumer out
  mm=$(cut -d. -f1-2 <<<"$ver")
  mkdir -p "$c"
  printf '%s\n' \
    'cmake_minimum_required(VERSION 3.25)' \
    'project(acs_deb_consumer LANGUAGES C CXX)' \
    "find_package(acs $mm REQUIRED COMPONENTS idl)" \
    'message(STATUS "acs ${acs_VERSION} from ${acs_DIR}")' \
    'add_executable(consumer main.cpp)' \
    'target_link_libraries(consumer PRIVATE acs::core acs::version acs::idl)' >"$c/CMakeLists.txt"
  cat >"$c/main.cpp" <<'EOF'
#include <cstdio>
#include <cstring>

#include "acs.h"
#include "acs/controller.hpp"
#include "acs/version.hpp"

int main() {
  acs::Controller controller;  // the core's archive links
  (void)controller;
  // The DDS type descriptors of libacs_idl.a.
  const dds_topic_descriptor_t& d = acs_msg_ControllerHealth_desc;
  if (std::strcmp(d.m_typename, "acs::msg::ControllerHealth") != 0) {
    std::printf("wrong descriptor %s\n", d.m_typename);
    return 1;
  }
  std::printf("%s|%s\n", acs::version(), acs::build_description());
  return 0;
}
EOF
  cmake -S "$c" -B "$c/b" -DCMAKE_BUILD_TYPE=Release >"$c/configure.log" 2>&1 ||
    { cat "$c/configure.log" >&2; fail "configure of a consumer of the installed libacs-dev"; }
  grep -q "acs $ver from /usr/lib/cmake/acs" "$c/configure.log" ||
    fail "the consumer found $(grep -o 'acs [0-9.]* from .*' "$c/configure.log" || echo 'no acs'), expected acs $ver from /usr/lib/cmake/acs"
  cmake --build "$c/b" -j1 >"$c/build.log" 2>&1 ||
    { cat "$c/build.log" >&2; fail "build of a consumer of the installed libacs-dev"; }
  out=$("$c/b/consumer") || fail "the libacs-dev consumer failed: $out"
  [[ $out == "$ver|$ver" || $out == "$ver|$ver ("* ]] || fail "the libacs-dev consumer printed '$out'"
  say "libacs-dev consumer: acs $ver from /usr/lib/cmake/acs; acs::core, acs::idl, acs::version link; prints $out"
}

fly_example1() {
  local scenario ctrl cfg domain tag out rc task_rc
  fly=$(mktemp -d)
  chmod 755 "$fly"   # the task runs as the user acs
  cd "$fly"
  scenario=/usr/share/acs/scenarios/example1.toml
  ctrl=$(/usr/bin/acs_sim --scenario "$scenario" --print-controller-config) ||
    fail "acs_sim --scenario $scenario --print-controller-config"
  [ "$ctrl" = /usr/share/acs/acs.toml ] ||
    fail "the installed scenario names $ctrl, expected /usr/share/acs/acs.toml"
  # The task flies its installed configuration when it is the scenario's controller.
  if cmp -s "$ctrl" /etc/acs/acs.toml; then
    cfg=/etc/acs/acs.toml
  else
    cfg=$ctrl
    say "/etc/acs/acs.toml differs from $ctrl: the task flies $ctrl"
  fi
  domain=$(( 100 + (RANDOM + $$) % 100 ))
  tag=acs-package-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')
  # The installed board configuration, pointed at loopback through its parameters.
  export ACS_DDS_INTERFACE=lo ACS_DDS_SELF=127.0.0.1 ACS_DDS_PEER=127.0.0.1
  export CYCLONEDDS_URI="file:///etc/acs/cyclonedds.xml,<Discovery><Tag>$tag</Tag></Discovery>"
  [ -e /sys/class/net/lo ] || fail "no loopback interface 'lo' here"
  local as_acs=()
  if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null 2>&1; then
    # As the unit runs it (setpriv execs: the pid is the task's, SIGTERM reaches it).
    as_acs=(setpriv --reuid=acs --regid=acs --init-groups --)
  fi
  out=$fly/out
  say "flying $scenario in $fly: acs_task ${as_acs[*]:+(as acs) }--config $cfg --lockstep, DDS domain $domain, tag $tag, CYCLONEDDS_URI=$CYCLONEDDS_URI (ACS_DDS_INTERFACE=lo)"
  "${as_acs[@]}" env CYCLONEDDS_URI="$CYCLONEDDS_URI" ACS_DDS_INTERFACE=lo \
    ACS_DDS_SELF=127.0.0.1 ACS_DDS_PEER=127.0.0.1 \
    /usr/bin/acs_task --config "$cfg" --domain "$domain" --lockstep >"$fly/task.log" 2>&1 &
  task_pid=$!
  set +e
  /usr/bin/acs_sim --scenario "$scenario" --controller dds-lockstep --domain "$domain" \
    --out "$out" --no-plots --max-wall-s 300 >"$fly/sim.log" 2>&1
  rc=$?
  # The operator's console, installed, against the installed task still running: its events
  # (the stream of the run, a late joiner's history), its health, and a command with its
  # acknowledgement.
  local ctl_rc=0 ctl_events ctl_health ctl_mode ctl
  ctl=(/usr/bin/acs_ctl --config "$cfg" --domain "$domain" --timeout 10)
  ctl_events=$("${ctl[@]}" events 2>&1) || ctl_rc=1
  ctl_health=$("${ctl[@]}" health --json 2>&1) || ctl_rc=1
  ctl_mode=$("${ctl[@]}" mode standby 2>&1) || ctl_rc=1
  set -e
  kill -TERM "$task_pid" 2>/dev/null || true
  task_rc=0
  wait "$task_pid" || task_rc=$?
  task_pid=""
  printf '%s\n' "$ctl_events" | sed 's/^/package: acs_ctl events: /'
  say "acs_ctl mode standby: $ctl_mode"
  [ "$ctl_rc" -eq 0 ] || fail "the installed acs_ctl against the installed acs_task failed (above)"
  for e in CONFIG_LOADED TASK_STARTED STREAM_STARTED; do
    grep -q " $e " <<<"$ctl_events" || fail "acs_ctl events: no $e event from the installed task"
  done
  grep -q '"cycles":15001' <<<"$ctl_health" ||
    fail "acs_ctl health --json: not the run's 15001 cycles: $ctl_health"
  grep -Eq '^accepted \(counter [0-9]+, mode [A-Z]+\)$' <<<"$ctl_mode" ||
    fail "acs_ctl mode standby was not accepted: $ctl_mode"
  if [ "$rc" -ne 0 ]; then
    tail -n 20 "$fly/sim.log" >&2
    tail -n 5 "$fly/task.log" >&2
    fail "acs_sim over DDS against the installed acs_task exited $rc"
  fi
  [ "$task_rc" -eq 0 ] || { tail -n 5 "$fly/task.log" >&2; fail "acs_task exited $task_rc"; }
  [ -f "$out/summary.json" ] || fail "no $out/summary.json"
  grep -v $'\r' "$fly/sim.log" | tail -n 12 | sed 's/^/package: sim: /' || true
  say "task: $(tail -n 1 "$fly/task.log")"
  python3 - "$out/summary.json" "$domain" <<'EOF' || fail "Example 1 over DDS between the installed programs (above)"
import json, sys
s = json.load(open(sys.argv[1]))
dds = s.get("dds", {})
print("package: summary: status %s, controller %s, psi0 %.3f deg, final psi %.3g deg, settled %s at %s s, "
      "steps %d, replies %s, reply timeouts %s, missing %d, domain %s"
      % (s["status"], s["controller"], s["psi0_deg"], s["psi_final_deg"], s["settled"],
         s["settle_time_s"], s["steps"], dds.get("replies"), dds.get("reply_timeouts"),
         s["replies_missing"], dds.get("domain_id")))
bad = []
if s["status"] != "ok": bad.append("status %r" % s["status"])
if not s["psi_final_deg"] < 0.1: bad.append("final psi %.3g deg is not below 0.1 deg" % s["psi_final_deg"])
if not s["psi0_deg"] > 50.0: bad.append("psi0 %.3f deg: not Example 1's 58.8 deg" % s["psi0_deg"])
if s["replies_missing"] != 0: bad.append("%d samples without a torque" % s["replies_missing"])
if dds.get("mode") != "lockstep": bad.append("dds mode %r, expected lockstep" % dds.get("mode"))
if str(dds.get("domain_id")) != sys.argv[2]: bad.append("domain %s, expected %s" % (dds.get("domain_id"), sys.argv[2]))
if bad:
    print("package: FAIL: " + "; ".join(bad), file=sys.stderr)
    sys.exit(1)
EOF
  cd "$work"
  rm -rf "$fly"
  fly=""
  unset ACS_DDS_INTERFACE ACS_DDS_SELF ACS_DDS_PEER CYCLONEDDS_URI
}

# ---------------------------------------------------------------------------- arm64
arm_part() {
  local build ver debver task_deb dev_deb x qemu out
  build=$(cd "$arm_arg" 2>/dev/null && pwd) || fail "no aarch64 build directory $arm_arg"
  [ -x "$build/src/task/acs_task" ] || fail "$build/src/task/acs_task is not built"
  file -b "$build/src/task/acs_task" | grep -q 'ARM aarch64' ||
    fail "$build/src/task/acs_task is not an aarch64 program: $(file -b "$build/src/task/acs_task")"
  qemu=$(command -v qemu-aarch64) || fail "qemu-aarch64 not found (toolchains/setup.sh)"
  debver=$(cpack_version "$build") ||
    fail "no CPACK_PACKAGE_VERSION/CPACK_DEBIAN_PACKAGE_RELEASE in $build/CPackConfig.cmake"
  ver=${debver%-*}
  say "arm64 part: build $build, version $debver"
  run_cpack "$build" "$work/deb-arm64"
  task_deb=$work/deb-arm64/acs-task_${debver}_arm64.deb
  dev_deb=$work/deb-arm64/libacs-dev_${debver}_arm64.deb
  for d in "$task_deb" "$dev_deb"; do
    [ -f "$d" ] || fail "cpack did not write $(basename "$d") (got: $(ls "$work/deb-arm64"))"
    dpkg-deb -I "$d" >"$work/info.txt"
    grep -q '^ Architecture: arm64$' "$work/info.txt" ||
      fail "$(basename "$d"): $(grep Architecture "$work/info.txt")"
    say "$(basename "$d"): Architecture arm64, Depends: $(deb_field "$d" Depends)"
  done
  lap "cpack -G DEB (arm64): $(cd "$work/deb-arm64" && ls -- *.deb | tr '\n' ' ')"
  local ddsc_pkg
  ddsc_pkg=$(dpkg -S /usr/lib/aarch64-linux-gnu/libddsc.so.0debian 2>/dev/null | head -n 1 | cut -d: -f1)
  [ -n "$ddsc_pkg" ] || fail "no arm64 Cyclone DDS runtime (libddsc0debian:arm64) installed"
  for dep in "$ddsc_pkg" libc6 libstdc++6 'adduser | systemd-sysusers'; do
    deb_field "$task_deb" Depends | grep -qF -- "$dep" ||
      fail "acs-task (arm64): Depends [$(deb_field "$task_deb" Depends)] lacks $dep"
  done
  say "acs-task (arm64): dpkg-shlibdeps resolved the arm64 libraries ($ddsc_pkg, libc6, libstdc++6 named)"
  local task_files=(/usr/bin/acs_task /etc/acs/acs.toml /etc/acs/cyclonedds.xml
    /etc/default/acs-task /lib/systemd/system/acs-task.service /usr/lib/sysusers.d/acs.conf
    /usr/share/doc/acs-task/copyright /usr/share/man/man1/acs_task.1.gz)
  grep -q '^ACS_MAN_PAGES:BOOL=ON' "$build/CMakeCache.txt" ||
    fail "$build was configured without man pages (ACS_MAN_PAGES is not ON: help2man or the emulator qemu-aarch64 was missing?)"
  [ -x "$build/src/ctl/acs_ctl" ] && task_files+=(/usr/bin/acs_ctl /usr/share/man/man1/acs_ctl.1.gz)
  check_contents "$task_deb" "${task_files[@]}"
  check_contents "$dev_deb" /usr/include/acs/controller.hpp /usr/include/acs/version.hpp \
    /usr/lib/libacs_core.a /usr/lib/libacs_version.a /usr/lib/cmake/acs/acsConfig.cmake
  dpkg-deb --ctrl-tarfile "$task_deb" | tar -xOf - ./conffiles >"$work/conffiles.arm64"
  printf '/etc/acs/acs.toml\n/etc/acs/cyclonedds.xml\n/etc/default/acs-task\n' |
    diff -u - "$work/conffiles.arm64" >&2 || fail "acs-task (arm64): conffiles differ (above)"

  x=$work/arm64-root
  mkdir -p "$x"
  dpkg-deb -x "$task_deb" "$x"
  file -b "$x/usr/bin/acs_task" | grep -q 'ARM aarch64' ||
    fail "the packaged acs_task is not aarch64: $(file -b "$x/usr/bin/acs_task")"
  say "packaged acs_task: $(file -b "$x/usr/bin/acs_task" | cut -d, -f1-2)"
  local help
  help=$("$qemu" -L / "$x/usr/bin/acs_task" --help 2>&1) || true
  if [[ $help == *--version* ]]; then
    out=$("$qemu" -L / "$x/usr/bin/acs_task" --version) || fail "qemu-aarch64 acs_task --version"
    case "$out" in
      "acs_task $ver" | "acs_task $ver ("*) say "qemu-aarch64 acs_task --version: $out" ;;
      *) fail "arm64 acs_task --version printed '$out'" ;;
    esac
  else
    say "arm64 acs_task --version: not offered by its --help (yet): skipped"
  fi
  out=$("$qemu" -L / "$x/usr/bin/acs_task" --config "$x/etc/acs/acs.toml" --check-config 2>&1) ||
    { echo "$out" >&2; fail "qemu-aarch64 acs_task --config <extracted>/etc/acs/acs.toml --check-config"; }
  say "qemu-aarch64 acs_task --check-config: $(tail -n 1 <<<"$out")"
  lap "arm64 packages checked"
}

if [ "$build_arg" != "-" ]; then
  host_part
fi
if [ -n "$arm_arg" ] && [ "$arm_arg" != "-" ]; then
  arm_part
fi
if [ "$build_arg" = "-" ] && { [ -z "$arm_arg" ] || [ "$arm_arg" = "-" ]; }; then
  fail "nothing to do: give a BUILD_DIR or an AARCH64_BUILD_DIR"
fi
say "OK in $((SECONDS - t_start)) s"
