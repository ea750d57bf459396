# Install rules and the CMake package: `cmake --install build --prefix P` gives
#   P/lib/libarmctl.a (or .so.0.2.0 with -DBUILD_SHARED_LIBS=ON), P/include/armctl/**,
#   P/bin/armctl, P/share/armctl/scenarios/, P/lib/cmake/armctl/armctlConfig*.cmake,
# so that an outside project does find_package(armctl 0.2 REQUIRED) and links armctl::armctl.
include(CMakePackageConfigHelpers)

set(ARMCTL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/armctl)

install(TARGETS armctl_core EXPORT armctlTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS armctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Public headers: every concern except the command line's.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/armctl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h"
        PATTERN "cli" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/generated/armctl/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/armctl)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/armctl/scenarios
        FILES_MATCHING PATTERN "*.yaml")
# The models the scenarios name (robot.file and plant.model: ../models/...).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/armctl/models)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/armctl)

install(EXPORT armctlTargets NAMESPACE armctl:: DESTINATION ${ARMCTL_INSTALL_CMAKEDIR})

# A static libarmctl.a carries its PRIVATE dependencies as link-only entries of armctl::armctl,
# so the package must find them too; a shared library hides them.
get_target_property(_armctl_type armctl_core TYPE)
if(_armctl_type STREQUAL "STATIC_LIBRARY")
  set(ARMCTL_STATIC_LIBRARY ON)
else()
  set(ARMCTL_STATIC_LIBRARY OFF)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/armctlConfig.cmake.in
  ${PROJECT_BINARY_DIR}/armctlConfig.cmake
  INSTALL_DESTINATION ${ARMCTL_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: minor versions may break the API, so 0.2 accepts 0.2.* only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/armctlConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/armctlConfig.cmake ${PROJECT_BINARY_DIR}/armctlConfigVersion.cmake
        DESTINATION ${ARMCTL_INSTALL_CMAKEDIR})

if(ARMCTL_BUILD_TESTS)
  # Installs into build/install-test and builds examples/ against it (scripts/test-install.sh).
  add_test(NAME install_examples
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-install.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_examples PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
