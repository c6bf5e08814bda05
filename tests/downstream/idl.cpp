// SPDX-License-Identifier: Apache-2.0
// Downstream use of the installed component idl (acs::idl): idlc's acs.h from the package's
// include/acs/idl and the type descriptors from libacs_idl.a. Checks the ControllerHealth
// descriptor's type name and sample size. Exit status 0 when they are the expected ones.
#include <cstdio>
#include <cstring>

#include "acs.h"

int main() {
  const dds_topic_descriptor_t& d = acs_msg_ControllerHealth_desc;
  const bool ok = std::strcmp(d.m_typename, "acs::msg::ControllerHealth") == 0 &&
                  d.m_size == sizeof(acs_msg_ControllerHealth);
  std::printf("%s: %s, %u bytes (sizeof %zu)\n", ok ? "OK" : "FAIL", d.m_typename,
              static_cast<unsigned>(d.m_size), sizeof(acs_msg_ControllerHealth));
  return ok ? 0 : 1;
}
