# The solver service: its logic as a library (tests link it), and the executable.
add_library(mwd_solver
  source/message_conversion.cpp
  source/solver_config.cpp
  source/solver_service.cpp
  source/solution_journal.cpp
)
add_library(mwd::solver ALIAS mwd_solver)
target_include_directories(mwd_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_solver
  PUBLIC mwd::core mwd::common mwd::transport spdlog::spdlog yaml-cpp
  PRIVATE mwd::runtime mwd_warnings)

if(MWD_WITH_FASTDDS)
  add_executable(mwd-solver main.cpp)
  target_link_libraries(mwd-solver PRIVATE mwd::solver mwd::service_bus mwd_version mwd_warnings)
endif()
