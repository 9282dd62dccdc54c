find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB ADAPTRACE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(adaptrace_tests ${ADAPTRACE_TEST_SOURCES})
target_link_libraries(adaptrace_tests PRIVATE adaptrace_core GTest::gtest_main Boost::headers)
target_compile_definitions(adaptrace_tests PRIVATE
  ADAPTRACE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ADAPTRACE_CLI="$<TARGET_FILE:adaptrace>"
  ADAPTRACE_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
add_dependencies(adaptrace_tests adaptrace)
gtest_discover_tests(adaptrace_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
