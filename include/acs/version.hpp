// SPDX-License-Identifier: Apache-2.0
// The project's version (the top-level CMakeLists.txt's project(acs VERSION ...), the one
// place it is written) and the description of the build: the version and, when the build
// was made from a git checkout, `git describe --always` with "-dirty" for local changes,
// evaluated at build time (src/version/CMakeLists.txt). Library acs::version (acs_version):
// plain C++, no OS, no allocation; builds for every target, bare metal included.
#pragma once

namespace acs {

// "0.2.0": the project version.
const char* version() noexcept;

// "0.2.0 (git v0.1-123-gabcdef-dirty)" from a checkout, "0.2.0" otherwise (a source tarball,
// no git, or a tree inside another project's repository).
const char* build_description() noexcept;

}  // namespace acs
