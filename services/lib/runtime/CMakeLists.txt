# What every service's main needs: logging, clean shutdown, YAML config reading.
add_library(mwd_runtime
  source/logging.cpp
  source/peer_text.cpp
  source/shutdown.cpp
  source/yaml_config.cpp
)
add_library(mwd::runtime ALIAS mwd_runtime)
target_include_directories(mwd_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_runtime PUBLIC mwd::base mwd::core spdlog::spdlog yaml-cpp PRIVATE mwd_warnings)
