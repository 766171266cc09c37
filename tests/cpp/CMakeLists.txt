# One test executable per core unit, each registered with ctest.
function(atstar_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE atstar::core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

atstar_add_test(test_astar)
atstar_add_test(test_heading_astar)
atstar_add_test(test_prepared)
atstar_add_test(test_thinning)
atstar_add_test(test_planning)
atstar_add_test(test_inflate)
atstar_add_test(test_pulling)
atstar_add_test(test_window)
atstar_add_test(test_raycast)
atstar_add_test(test_tracking)
atstar_add_test(test_perception)
atstar_add_test(test_safety)
atstar_add_test(test_footprint)

# The thinning test once more against the core's thinning built with the
# portable two-word type (what compilers without vector extensions use).
add_executable(test_thinning_portable test_thinning.cpp ${PROJECT_SOURCE_DIR}/cpp/src/thinning.cpp)
target_compile_definitions(test_thinning_portable PRIVATE ATSTAR_PORTABLE_PAIRS=1)
target_link_libraries(test_thinning_portable PRIVATE atstar::core)
target_include_directories(test_thinning_portable PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME test_thinning_portable COMMAND test_thinning_portable)
