# SPDX-License-Identifier: Apache-2.0
# Writes the acs_version source (acs::version(), acs::build_description()) at build time:
#   cmake -DACS_VERSION=0.2.0 -DACS_SOURCE_DIR=<source tree> -DACS_GIT=<git or empty>
#         -DACS_TEMPLATE=<version_info.cpp.in> -DACS_OUTPUT=<generated .cpp> -P generate.cmake
# Run by the custom target acs_version_describe on every build (src/version/CMakeLists.txt).
# configure_file() rewrites the output only when its text changes, so an unchanged tree
# leaves the .cpp's timestamp alone and nothing is recompiled or relinked.
#
# The description is `git describe --always` plus "-dirty" when tracked files differ from
# HEAD, the meaning of `git describe --always --dirty`. It is computed with two read-only
# commands because `git describe --dirty` refreshes and rewrites .git/index under
# .git/index.lock (even with --no-optional-locks, git 2.39): a build running next to a
# `git commit` would make one of them fail on the lock. `git status --no-optional-locks`
# refreshes in memory only.
#
# No git, no checkout, or a source tree inside another repository (acs vendored into a
# parent project: describing the parent would be wrong): the description is the version.
foreach(_v ACS_VERSION ACS_SOURCE_DIR ACS_TEMPLATE ACS_OUTPUT)
  if(NOT DEFINED ${_v} OR "${${_v}}" STREQUAL "")
    message(FATAL_ERROR "generate.cmake: -D${_v}=... is required")
  endif()
endforeach()

set(ENV{GIT_OPTIONAL_LOCKS} 0)
set(_describe "")
if(ACS_GIT AND EXISTS "${ACS_GIT}")
  execute_process(
    COMMAND "${ACS_GIT}" -C "${ACS_SOURCE_DIR}" rev-parse --show-toplevel
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _top ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_rc EQUAL 0 AND NOT _top STREQUAL "")
    file(REAL_PATH "${_top}" _top)
    file(REAL_PATH "${ACS_SOURCE_DIR}" _src)
    if(_top STREQUAL _src)
      execute_process(
        COMMAND "${ACS_GIT}" -C "${ACS_SOURCE_DIR}" --no-optional-locks describe --always
        RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(_rc EQUAL 0 AND NOT _out STREQUAL "")
        set(_describe "${_out}")
        execute_process(
          COMMAND "${ACS_GIT}" -C "${ACS_SOURCE_DIR}" --no-optional-locks status --porcelain
                  --untracked-files=no --ignore-submodules=none
          RESULT_VARIABLE _rc OUTPUT_VARIABLE _changes ERROR_QUIET
          OUTPUT_STRIP_TRAILING_WHITESPACE)
        if(NOT _rc EQUAL 0)
          set(_describe "${_describe}-unknown")  # describable but status failed: say so
        elseif(NOT _changes STREQUAL "")
          set(_describe "${_describe}-dirty")
        endif()
      endif()
    endif()
  endif()
endif()

# C string literal: a ref name may hold a quote or a backslash.
string(REPLACE "\\" "\\\\" _describe "${_describe}")
string(REPLACE "\"" "\\\"" _describe "${_describe}")
set(ACS_VERSION_TEXT "${ACS_VERSION}")
if(_describe STREQUAL "")
  set(ACS_BUILD_DESCRIPTION "${ACS_VERSION}")
else()
  set(ACS_BUILD_DESCRIPTION "${ACS_VERSION} (git ${_describe})")
endif()
configure_file("${ACS_TEMPLATE}" "${ACS_OUTPUT}" @ONLY)
