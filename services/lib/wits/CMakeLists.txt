# WITS level 0: the record encoder and the records the gateway sends (survey, live toolface,
# heartbeat). Pure code: the gateway owns the serial port or TCP socket they go out on.
add_library(mwd_wits source/wits0.cpp source/wits_records.cpp)
add_library(mwd::wits ALIAS mwd_wits)
target_include_directories(mwd_wits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_wits PUBLIC mwd::core PRIVATE mwd_warnings)
