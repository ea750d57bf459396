# armctl's examples: a separate project that uses the *installed* package only.
#   cmake --install build --prefix /opt/armctl
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/armctl && cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(armctl_examples LANGUAGES C CXX)

find_package(armctl 0.2 REQUIRED)

# Simulate the paper's case study from C++ and print its metrics.
add_executable(simulate_paper simulate_paper.cpp)
target_link_libraries(simulate_paper PRIVATE armctl::armctl)
target_compile_definitions(simulate_paper PRIVATE ARMCTL_EXAMPLE_SCENARIOS="${armctl_SCENARIOS_DIR}")

# The real-time controller in a hand-written 1 kHz loop against a simulated plant.
add_executable(rt_loop rt_loop.cpp)
target_link_libraries(rt_loop PRIVATE armctl::armctl)
target_compile_definitions(rt_loop PRIVATE ARMCTL_EXAMPLE_SCENARIOS="${armctl_SCENARIOS_DIR}")

# The same loop in C through armctl/c_api.h (linked with the C++ linker: libarmctl is C++).
add_executable(c_controller c_controller.c)
target_link_libraries(c_controller PRIVATE armctl::armctl m)
target_compile_definitions(c_controller PRIVATE ARMCTL_EXAMPLE_SCENARIOS="${armctl_SCENARIOS_DIR}")
set_target_properties(c_controller PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)

# A URDF arm (the Franka Panda) from C++ without a scenario file: model, regressor check, and
# the paper's controller against a plant with a payload the model does not know.
add_executable(urdf_arm urdf_arm.cpp)
target_link_libraries(urdf_arm PRIVATE armctl::armctl)
target_compile_definitions(urdf_arm PRIVATE ARMCTL_EXAMPLE_MODELS="${armctl_MODELS_DIR}")

enable_testing()
add_test(NAME simulate_paper COMMAND simulate_paper)
add_test(NAME rt_loop COMMAND rt_loop)
add_test(NAME c_controller COMMAND c_controller)
add_test(NAME urdf_arm COMMAND urdf_arm)
