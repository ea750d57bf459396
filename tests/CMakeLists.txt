find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file: tests/<concern>/<name>_test.cpp -> test_<concern>_<name>.
file(GLOB_RECURSE ARMCTL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(ARMCTL_CROSSCHECK_TESTS mujoco_crosscheck_test.cpp kdl_crosscheck_test.cpp
    serial_chain_mujoco_test.cpp serial_chain_kdl_test.cpp)
foreach(src ${ARMCTL_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(concern ${dir} NAME)
  get_filename_component(file ${src} NAME)
  if(file IN_LIST ARMCTL_CROSSCHECK_TESTS AND NOT ARMCTL_CROSSCHECK)
    continue()
  endif()
  if(ARMCTL_SANITIZE)
    # Suites that replace malloc to prove allocation-freedom clash with ASan's allocator.
    file(READ ${src} _text)
    string(REGEX MATCH "malloc_counter.hpp|__libc_malloc" _replaces_malloc "${_text}")
    if(NOT concern IN_LIST ARMCTL_SANITIZE_TESTS OR _replaces_malloc)
      continue()
    endif()
  endif()
  set(target test_${concern}_${name})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE armctl_core GTest::gtest_main Boost::headers fmt::fmt)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_options(${target} PRIVATE ${ARMCTL_WARNINGS})
  target_compile_definitions(${target} PRIVATE
    ARMCTL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ARMCTL_BINARY="$<TARGET_FILE:armctl>")
  add_dependencies(${target} armctl)
  if(MPI_CXX_FOUND)  # the sweep tests also run `mpirun -n 2 armctl sweep run --mpi`
    target_compile_definitions(${target} PRIVATE ARMCTL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  if(file MATCHES "mujoco_(crosscheck_)?test.cpp$")  # mujoco::mujoco is found (and fixed) at the top
    target_link_libraries(${target} PRIVATE mujoco::mujoco)
  elseif(file MATCHES "kdl_(crosscheck_)?test.cpp$")
    find_package(orocos_kdl REQUIRED CONFIG)
    target_include_directories(${target} PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
  endif()
  gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# The committed .clang-format holds for every C/C++ file (scripts/check-format.sh).
find_program(ARMCTL_CLANG_FORMAT NAMES clang-format clang-format-14)
if(ARMCTL_CLANG_FORMAT AND NOT ARMCTL_SANITIZE)
  add_test(NAME clang_format
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-format.sh ${ARMCTL_CLANG_FORMAT})
endif()
