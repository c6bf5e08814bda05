# ACS task support: configuration (init-time parsing, toml++ header-only, no exceptions).
add_library(acs_task_config STATIC config.cpp)
add_library(acs::task_config ALIAS acs_task_config)
target_include_directories(acs_task_config PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(acs_task_config PUBLIC acs::core)
