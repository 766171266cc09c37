# The atstar C++ core: a static, position-independent library that builds and
# tests without Python or pybind11.
add_library(atstar_core STATIC
  src/types.cpp
  src/astar.cpp
  src/heading_astar.cpp
  src/prepared_grid.cpp
  src/thinning.cpp
  src/goal.cpp
  src/smoothing.cpp
  src/pulling.cpp
  src/window.cpp
  src/components.cpp
  src/los.cpp
  src/planner.cpp
  src/vfh.cpp
  src/inflate.cpp
  src/raycast.cpp
  src/tracking.cpp
  src/perception.cpp
  src/safety.cpp
  src/footprint.cpp
)
add_library(atstar::core ALIAS atstar_core)
target_include_directories(atstar_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(atstar_core PUBLIC Eigen3::Eigen)
target_compile_features(atstar_core PUBLIC cxx_std_17)
set_target_properties(atstar_core PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_EXTENSIONS OFF)

if(MSVC)
  target_compile_options(atstar_core PRIVATE /W4 $<$<BOOL:${ATSTAR_WARNINGS_AS_ERRORS}>:/WX>)
else()
  target_compile_options(atstar_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                         $<$<BOOL:${ATSTAR_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

# The simulator's ray casting and the follower's perception and tracking repeat
# numpy's arithmetic operation for operation: no fused multiply-adds there.
if(NOT MSVC)
  set_source_files_properties(src/raycast.cpp src/tracking.cpp src/perception.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
