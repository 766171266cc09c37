# Find Eigen 3 without anything installed by hand.
#
# Order: an Eigen3 CMake config already on CMAKE_PREFIX_PATH (for example
# Debian's libeigen3-dev), then PyPI's cmeel-eigen, whose config lives under
# <site-packages>/cmeel.prefix. CMake does not search that prefix by itself, so
# we ask the build's Python interpreter where its site-packages are (inside
# pip's isolated build environment that is the overlay holding cmeel-eigen).

find_package(Eigen3 3.3 CONFIG QUIET NO_MODULE)

if(NOT TARGET Eigen3::Eigen)
  if(NOT Python_EXECUTABLE)
    find_package(Python COMPONENTS Interpreter QUIET)
  endif()
  if(Python_EXECUTABLE)
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -c
              "import os, sys; print(';'.join(p + '/cmeel.prefix' for p in sys.path if p and os.path.isdir(p + '/cmeel.prefix')))"
      OUTPUT_VARIABLE _atstar_cmeel_prefixes
      OUTPUT_STRIP_TRAILING_WHITESPACE
      RESULT_VARIABLE _atstar_cmeel_rc)
    if(_atstar_cmeel_rc EQUAL 0 AND _atstar_cmeel_prefixes)
      list(APPEND CMAKE_PREFIX_PATH ${_atstar_cmeel_prefixes})
      find_package(Eigen3 3.3 CONFIG QUIET NO_MODULE)
    endif()
  endif()
endif()

if(NOT TARGET Eigen3::Eigen)
  message(FATAL_ERROR
    "atstar needs Eigen 3. Install it with 'python -m pip install cmeel-eigen' "
    "(and pass -DPython_EXECUTABLE=<that python>), or 'apt-get install libeigen3-dev'.")
endif()
message(STATUS "atstar: Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")
