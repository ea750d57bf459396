# libFuzzer targets (scripts/fuzz.sh; clang only). Each links just the reader it fuzzes, built
# with -fsanitize=fuzzer,address,undefined, so the fuzz build stays small.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ARMCTL_FUZZ needs clang (CXX=clang++-14)")
endif()
set(_fuzz_flags -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all -g -O1)
set(_readers
  ${PROJECT_SOURCE_DIR}/src/armctl/io/yaml_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/armctl/io/log_csv.cpp
  ${PROJECT_SOURCE_DIR}/src/armctl/io/files.cpp
  ${PROJECT_SOURCE_DIR}/src/armctl/io/xxh64.cpp
  ${PROJECT_SOURCE_DIR}/src/armctl/io/limits.cpp
  ${PROJECT_SOURCE_DIR}/src/armctl/simulation/log.cpp
  ${PROJECT_SOURCE_DIR}/src/armctl/names.cpp)
foreach(name yaml_reader log_reader)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp ${_readers})
  target_compile_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
  target_compile_features(fuzz_${name} PRIVATE cxx_std_20)
  target_link_libraries(fuzz_${name} PRIVATE Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
endforeach()
