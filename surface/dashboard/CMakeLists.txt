# mwd-dashboard: the rig's live web dashboard and Foxglove WebSocket server. The page's files
# (web/) are turned into a C++ source at build time, so the binary serves them with no file or
# network access. websocketpp (header-only) runs on standalone asio.
if(NOT TARGET mwd::recorder_dds)
  message(STATUS "mwd-dashboard: needs the Fast DDS recorder, not built")
  return()
endif()
find_path(MWD_WEBSOCKETPP_INCLUDE websocketpp/server.hpp)
find_path(MWD_ASIO_INCLUDE asio.hpp)
if(NOT MWD_WEBSOCKETPP_INCLUDE OR NOT MWD_ASIO_INCLUDE)
  message(FATAL_ERROR "mwd-dashboard needs websocketpp and asio: apt-get install libwebsocketpp-dev libasio-dev (deploy/install-deps.sh)")
endif()

set(_dashboard_assets index.html style.css app.js)
set(_dashboard_asset_files)
foreach(_asset IN LISTS _dashboard_assets)
  list(APPEND _dashboard_asset_files ${CMAKE_CURRENT_SOURCE_DIR}/web/${_asset})
endforeach()
set(_dashboard_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp)
add_custom_command(
  OUTPUT ${_dashboard_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DASSET_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web
          "-DASSETS=${_dashboard_assets}" -DOUTPUT=${_dashboard_assets_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${_dashboard_asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the dashboard's page"
  VERBATIM)

add_library(mwd_dashboard_lib
  assets.cpp
  dashboard_config.cpp
  dashboard_model.cpp
  dashboard_server.cpp
  foxglove_protocol.cpp
  json_messages.cpp
  ${_dashboard_assets_cpp}
)
add_library(mwd::dashboard_lib ALIAS mwd_dashboard_lib)
target_include_directories(mwd_dashboard_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mwd_dashboard_lib SYSTEM PRIVATE ${MWD_WEBSOCKETPP_INCLUDE} ${MWD_ASIO_INCLUDE})
target_compile_definitions(mwd_dashboard_lib PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(mwd_dashboard_lib
  PUBLIC mwd::core mwd::transport nlohmann_json::nlohmann_json spdlog::spdlog yaml-cpp
  PRIVATE mwd::runtime Threads::Threads mwd_warnings)

# The bus side (typed subscriptions and the verbatim readers) apart from the logic.
add_library(mwd_dashboard_bus bus_feed.cpp)
target_link_libraries(mwd_dashboard_bus
  PUBLIC mwd::dashboard_lib mwd::transport_fastdds
  PRIVATE mwd::recorder_dds mwd_warnings)

add_executable(mwd-dashboard main.cpp)
target_link_libraries(mwd-dashboard PRIVATE mwd_dashboard_bus mwd::dashboard_lib mwd::service_bus mwd::runtime
  CLI11::CLI11 mwd_version mwd_warnings)
