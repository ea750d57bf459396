# `cmake --build build --target docs`: the Doxygen API reference of the documented public
# headers, into build/docs/html. Any Doxygen warning (an undocumented member, a wrong \param) is
# an error, so the target fails when a documented header loses its documentation.
find_package(Doxygen)
if(NOT DOXYGEN_FOUND)
  message(STATUS "doxygen not found: no docs target")
  return()
endif()
# The headers whose every entity carries a Doxygen comment (the embedding API).
set(ARMCTL_DOCUMENTED_HEADERS
  ${PROJECT_SOURCE_DIR}/src/armctl/rt/controller.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/c_api.h
  ${PROJECT_SOURCE_DIR}/src/armctl/trajectory/streamed.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/trajectory/trajectory.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/io/scenario.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/types.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/model/manipulator.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/model/payload.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/control/controller.hpp)
# Every header of the simulation, analysis, app and registry concerns (a new one there must come
# documented).
file(GLOB _armctl_documented_dirs CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/armctl/simulation/*.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/analysis/*.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/app/*.hpp
  ${PROJECT_SOURCE_DIR}/src/armctl/registry/*.hpp)
list(SORT _armctl_documented_dirs)
list(APPEND ARMCTL_DOCUMENTED_HEADERS ${_armctl_documented_dirs})
list(JOIN ARMCTL_DOCUMENTED_HEADERS " " ARMCTL_DOXYGEN_INPUT)
configure_file(${CMAKE_CURRENT_LIST_DIR}/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
add_custom_target(docs
  COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
  DEPENDS ${ARMCTL_DOCUMENTED_HEADERS}
  COMMENT "Doxygen API reference (warnings are errors)"
  VERBATIM)

if(ARMCTL_BUILD_TESTS)
  add_test(NAME doxygen COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target docs)
endif()
