cmake_minimum_required(VERSION 3.25)
project(armctl VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Tests, benchmarks and cross-checks are for armctl's own development: off when armctl is a
# subproject (add_subdirectory / FetchContent) of someone else's build.
option(ARMCTL_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(ARMCTL_BUILD_BENCH "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(ARMCTL_CROSSCHECK "Build the MuJoCo and Orocos KDL cross-check tests" ${PROJECT_IS_TOP_LEVEL})
option(ARMCTL_BUILD_DOCS "Add the Doxygen API reference target (docs)" ${PROJECT_IS_TOP_LEVEL})
option(ARMCTL_INSTALL "Generate the install rules and the armctl CMake package" ON)
option(ARMCTL_BUILD_PYTHON "Build the Python module (pybind11, NumPy)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
find_package(NLopt REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(urdfdom REQUIRED CONFIG)  # model/urdf_loader: URDF files
find_package(Threads REQUIRED)
# The MuJoCo plant (simulation/plant_mujoco.cpp) and the cross-check tests.
find_package(mujoco REQUIRED CONFIG)
# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ (a libqhull-dev path; not a declared
# dependency, and MuJoCo's public headers do not include it): drop include dirs that do not exist.
get_target_property(_mujoco_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_inc_existing "")
foreach(_dir IN LISTS _mujoco_inc)
  if(EXISTS "${_dir}")
    list(APPEND _mujoco_inc_existing "${_dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_inc_existing}")
include(GNUInstallDirs)

# Version and git revision, baked into every summary.json. The version comes from project(); the
# revision is taken at every build (cmake/GitRevision.cmake), so it names the sources built.
configure_file(src/armctl/version.hpp.in ${PROJECT_BINARY_DIR}/generated/armctl/version.hpp @ONLY)
set(ARMCTL_GIT_REVISION_CPP ${PROJECT_BINARY_DIR}/generated/armctl/git_revision.cpp)
set(_git_revision_cmd ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUTPUT=${ARMCTL_GIT_REVISION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake)
execute_process(COMMAND ${_git_revision_cmd})  # so that the file exists for the first build
add_custom_target(armctl_git_revision COMMAND ${_git_revision_cmd}
                  BYPRODUCTS ${ARMCTL_GIT_REVISION_CPP} VERBATIM)

set(ARMCTL_WARNINGS -Wall -Wextra -Wpedantic -Wno-maybe-uninitialized)

# scripts/sanitize.sh: AddressSanitizer (leaks included) + UndefinedBehaviorSanitizer with
# float-cast-overflow (GCC's `undefined` group omits it), halting on the first report. Only the
# library, the CLI and the test folders in ARMCTL_SANITIZE_TESTS are built (docs/security.md).
option(ARMCTL_SANITIZE "Build with -fsanitize=address,undefined,float-cast-overflow" OFF)
set(ARMCTL_SANITIZE_TESTS "io;cli;simulation;analysis;tuning" CACHE STRING
    "test folders built in a sanitizer build (suites that replace malloc are always left out)")
if(ARMCTL_SANITIZE)
  set(_san -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${_san})
  add_link_options(${_san})
endif()

# scripts/fuzz.sh: libFuzzer targets (clang) for the YAML and log readers, in fuzz/.
option(ARMCTL_FUZZ "Build the libFuzzer targets (needs clang and libclang-rt-dev)" OFF)

# The library: every concern under src/armctl except the CLI. Installed as armctl::armctl.
# Eigen, yaml-cpp and nlohmann-json appear in public headers (types, io/scenario, analysis), so they
# are PUBLIC; the solvers, fmt and TBB are implementation details (PRIVATE).
file(GLOB_RECURSE ARMCTL_LIB_SOURCES CONFIGURE_DEPENDS src/armctl/*.cpp)
list(FILTER ARMCTL_LIB_SOURCES EXCLUDE REGEX "src/armctl/cli/")
add_library(armctl_core ${ARMCTL_LIB_SOURCES} ${ARMCTL_GIT_REVISION_CPP})
add_dependencies(armctl_core armctl_git_revision)
add_library(armctl::armctl ALIAS armctl_core)
set_target_properties(armctl_core PROPERTIES
  OUTPUT_NAME armctl EXPORT_NAME armctl
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  POSITION_INDEPENDENT_CODE ON)  # the Python module links it into a shared object
target_include_directories(armctl_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(armctl_core PRIVATE ${ARMCTL_WARNINGS})
target_compile_features(armctl_core PUBLIC cxx_std_20)
target_link_libraries(armctl_core
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE Boost::headers
          SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
          NLopt::nlopt fmt::fmt TBB::tbb Threads::Threads mujoco::mujoco urdfdom::urdfdom_model)

# The command line: one file per subcommand, registered statically.
file(GLOB ARMCTL_CLI_SOURCES CONFIGURE_DEPENDS src/armctl/cli/*.cpp)
add_executable(armctl ${ARMCTL_CLI_SOURCES})
target_compile_options(armctl PRIVATE ${ARMCTL_WARNINGS})
target_link_libraries(armctl PRIVATE armctl_core CLI11::CLI11 fmt::fmt TBB::tbb)
# armctl reproduce: default scenarios directory. An installed armctl looks for its own,
# PREFIX/share/armctl/scenarios, relative to its executable (so a moved prefix still works); a
# build-tree binary falls back to the source tree's.
file(RELATIVE_PATH ARMCTL_SCENARIOS_FROM_BIN
     ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/armctl/scenarios)
target_compile_definitions(armctl PRIVATE ARMCTL_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
                                          ARMCTL_SCENARIOS_FROM_BIN="${ARMCTL_SCENARIOS_FROM_BIN}")
# armctl sweep run --mpi: optional, on when an MPI (Debian: libopenmpi-dev) is found.
option(ARMCTL_MPI "Build armctl sweep run --mpi when MPI is found" ON)
if(ARMCTL_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(armctl PRIVATE MPI::MPI_CXX)
  target_compile_definitions(armctl PRIVATE ARMCTL_HAVE_MPI=1)
endif()

if(ARMCTL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(ARMCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARMCTL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ARMCTL_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ARMCTL_INSTALL)
  include(cmake/ArmctlInstall.cmake)
endif()
if(ARMCTL_BUILD_DOCS)
  include(cmake/ArmctlDocs.cmake)
endif()
