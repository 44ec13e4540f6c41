# mwd-monitor: the legacy host's side of the serial line (decodes and prints frames).
add_executable(mwd-monitor main.cpp)
target_link_libraries(mwd-monitor PRIVATE mwd::serial mwd::core mwd::service
  yaml-cpp util mwd_version mwd_warnings)
