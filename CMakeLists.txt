# Delamination plugin for YADE 2025.2.0.
#
# Configure inside the Debian 13 environment (scripts/yade-env does this):
#   cmake -S . -B build -DYADE_SOURCE_DIR=/opt/yade-src
# The compile definitions are derived from the installed YADE's own
# yade.config.features and yade.log.getMaxLevel(), following the mapping in
# YADE's CMakeLists.txt, so that the plugin's view of every YADE class matches
# the binary it is loaded into.
cmake_minimum_required(VERSION 3.16)
project(yade_delam CXX)

set(YADE_SOURCE_DIR "" CACHE PATH "YADE source tree of exactly the installed release (headers)")
set(YADE_EXECUTABLE yade CACHE STRING "YADE executable whose build the plugin must match")
set(YADE_LIBDIR /usr/lib/x86_64-linux-gnu/yade-double CACHE PATH "YADE's libDir (libyade.so)")
if(NOT EXISTS "${YADE_SOURCE_DIR}/lib/base/Math.hpp")
  message(FATAL_ERROR "YADE_SOURCE_DIR='${YADE_SOURCE_DIR}' is not a YADE source tree")
endif()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# --- what the installed YADE was built with ---------------------------------
if(NOT YADE_FEATURES)
  file(WRITE ${CMAKE_BINARY_DIR}/yade_features.py
    "import yade.config, yade.log\n"
    "print('FEATURES=' + ';'.join(yade.config.features))\n"
    "print('MAXLOG=%d' % yade.log.getMaxLevel())\n"
    "print('VERSION=' + yade.config.version)\n"
    "print('REALBIT=%d' % yade.config.highPrecisionBits)\n"
    "print('REALDEC=%d' % yade.config.highPrecisionDecimalPlaces)\n")
  execute_process(COMMAND ${YADE_EXECUTABLE} -n -x ${CMAKE_BINARY_DIR}/yade_features.py
    OUTPUT_VARIABLE _probe ERROR_VARIABLE _probe_err RESULT_VARIABLE _rc)
  string(REGEX MATCH "FEATURES=([^\n]*)" _m "${_probe}")
  set(_features "${CMAKE_MATCH_1}")
  string(REGEX MATCH "MAXLOG=([0-9]+)" _m "${_probe}")
  set(_maxlog "${CMAKE_MATCH_1}")
  string(REGEX MATCH "VERSION=([^\n]*)" _m "${_probe}")
  set(_version "${CMAKE_MATCH_1}")
  string(REGEX MATCH "REALBIT=([0-9]+)" _m "${_probe}")
  set(YADE_REAL_BIT "${CMAKE_MATCH_1}" CACHE INTERNAL "")
  string(REGEX MATCH "REALDEC=([0-9]+)" _m "${_probe}")
  set(YADE_REAL_DEC "${CMAKE_MATCH_1}" CACHE INTERNAL "")
  if(NOT _rc EQUAL 0 OR _maxlog STREQUAL "")
    message(FATAL_ERROR "cannot query ${YADE_EXECUTABLE} for its features:\n${_probe}\n${_probe_err}")
  endif()
  file(READ "${YADE_SOURCE_DIR}/RELEASE" _src_release)
  string(STRIP "${_src_release}" _src_release)
  if(NOT _src_release STREQUAL _version)
    message(FATAL_ERROR "headers are YADE ${_src_release} but ${YADE_EXECUTABLE} is ${_version}")
  endif()
  set(YADE_FEATURES "${_features}" CACHE INTERNAL "")
  set(YADE_MAX_LOG_LEVEL "${_maxlog}" CACHE INTERNAL "")
  set(YADE_VERSION "${_version}" CACHE INTERNAL "")
endif()
message(STATUS "YADE ${YADE_VERSION}, features: ${YADE_FEATURES}, MAX_LOG_LEVEL=${YADE_MAX_LOG_LEVEL}")

# Feature name -> definitions, as in YADE's CMakeLists.txt.
set(_map_LOGGER "YADE_BOOST_LOG;BOOST_LOG_DYN_LINK")
set(_map_COMPLEX_MP "YADE_COMPLEX_MP")
set(_map_MPFR "YADE_MPFR")
set(_map_VTK "YADE_VTK")
set(_map_OPENMP "YADE_OPENMP")
set(_map_GTS "YADE_GTS")
set(_map_QT5 "YADE_OPENGL;YADE_QT5;QT_NO_KEYWORDS")
set(_map_MPI "YADE_MPI")
set(_map_LS_DEM "YADE_LS_DEM")
set(_map_FEMLIKE "YADE_FEM")
set(_map_GL2PS "YADE_GL2PS")
set(_map_LBMFLOW "LBM_ENGINE")
set(_map_POTENTIAL_PARTICLES "YADE_POTENTIAL_PARTICLES")
set(_map_POTENTIAL_BLOCKS "YADE_POTENTIAL_BLOCKS")
set(_map_CGAL "YADE_CGAL")
set(_map_PFVFLOW "FLOW_ENGINE")
set(_map_LINSOLV "LINSOLV")
set(_map_SPH "YADE_SPH")
set(_map_DEFORM "YADE_DEFORM")
set(_map_LIQMIGRATION "YADE_LIQMIGRATION")
set(_map_MASK_ARBITRARY "YADE_MASK_ARBITRARY")
set(_map_THERMAL "THERMAL")
set(_map_PARTIALSAT "PARTIALSAT")
set(_map_TWOPHASEFLOW "TWOPHASEFLOW")
set(_map_PROFILING "USE_TIMING_DELTAS;ISC_TIMING")
set(_map_USEFUL_ERRORS "")
set(_map_MPC "")
set(YADE_DEFINITIONS MAX_LOG_LEVEL=${YADE_MAX_LOG_LEVEL} YADE_REAL_BIT=${YADE_REAL_BIT} YADE_REAL_DEC=${YADE_REAL_DEC} YADE_ODEINT)
foreach(_f IN LISTS YADE_FEATURES)
  if(NOT DEFINED _map_${_f})
    message(FATAL_ERROR "YADE feature ${_f} has no known compile definition: extend the map in CMakeLists.txt")
  endif()
  list(APPEND YADE_DEFINITIONS ${_map_${_f}})
endforeach()
if(NOT "VECTORIZE" IN_LIST YADE_FEATURES)
  list(APPEND YADE_DEFINITIONS EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT)
endif()

find_package(Python3 REQUIRED COMPONENTS Development)
find_package(Eigen3 REQUIRED NO_MODULE)
set(_inc ${YADE_SOURCE_DIR} ${Python3_INCLUDE_DIRS})
if("OPENMP" IN_LIST YADE_FEATURES)
  find_package(OpenMP REQUIRED)
endif()
if("MPI" IN_LIST YADE_FEATURES)
  find_package(MPI REQUIRED COMPONENTS CXX)
  list(APPEND _inc ${MPI_CXX_INCLUDE_DIRS})
endif()

# --- the plugin ---------------------------------------------------------------
file(GLOB DELAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/pkg/*.cpp)
add_library(delam SHARED ${DELAM_SOURCES})
target_include_directories(delam SYSTEM PRIVATE ${_inc})
target_compile_definitions(delam PRIVATE ${YADE_DEFINITIONS})
# -g: symbols and lines for profilers (perf); the code is the same as without. -fno-math-errno: a square root is one
# instruction, which the bond loop's vectorised kinematics need (errno is never read)
target_compile_options(delam PRIVATE -Wall -Wextra -Wno-unused-parameter -g -fno-math-errno)
# The integrator's x86-64-v3 clone without fused multiply-adds: its results then equal the baseline's to the bit
set_source_files_properties(${CMAKE_SOURCE_DIR}/pkg/LatticeIntegrator.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(delam PRIVATE Eigen3::Eigen -L${YADE_LIBDIR} yade)
if("OPENMP" IN_LIST YADE_FEATURES)
  target_link_libraries(delam PRIVATE OpenMP::OpenMP_CXX)
endif()
# YADE loads every lib*.so below its libDir at boot; scripts/yade-env exposes
# this folder there.
set_target_properties(delam PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugin)
install(TARGETS delam LIBRARY DESTINATION ${YADE_LIBDIR}/delam)
