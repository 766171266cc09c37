# The extension module atstar._core, linked statically to the core.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_core MODULE module.cpp bind_astar.cpp bind_heading_astar.cpp bind_thinning.cpp bind_planning.cpp bind_inflate.cpp bind_window.cpp
                   bind_components.cpp bind_raycast.cpp bind_tracking.cpp bind_perception.cpp bind_safety.cpp
                   bind_footprint.cpp)
target_link_libraries(_core PRIVATE atstar::core)
target_compile_definitions(_core PRIVATE ATSTAR_VERSION_INFO="${PROJECT_VERSION}")
if(ATSTAR_ROS_PACKAGE)  # colcon: beside the Python package, in the install prefix's site-packages
  set(ATSTAR_PYTHON_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages" PARENT_SCOPE)
  install(TARGETS _core DESTINATION "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages/atstar")
else()
  install(TARGETS _core DESTINATION atstar)
endif()
