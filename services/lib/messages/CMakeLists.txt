# The messages the services exchange, as plain structs, and the topic of each. Header-only, the
# standard library only: the transports, the recorder and the services all name them.
add_library(mwd_messages INTERFACE)
add_library(mwd::messages ALIAS mwd_messages)
target_include_directories(mwd_messages INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
