# SPDX-License-Identifier: Apache-2.0
# acs_ctl: the operator's console (docs/operations.md). A host program on the task's DDS
# adapter (the operator role of acs::task_dds), built and installed with acs_task.
add_executable(acs_ctl main.cpp)
target_link_libraries(acs_ctl PRIVATE acs_task_dds acs::version)
