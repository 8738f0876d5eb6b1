cmake_minimum_required(VERSION 3.18)
project(slidechain_sph LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.2 REQUIRED)  # Debian nlohmann-json3-dev

add_library(slidechain_sph
  src/rheology.cpp
  src/neighbours.cpp
  src/case.cpp
  src/solver.cpp
  src/wall_guard.cpp
  src/output.cpp
  src/time_loop.cpp)
target_include_directories(slidechain_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slidechain_sph PUBLIC OpenMP::OpenMP_CXX PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(slidechain_sph PRIVATE -Wall -Wextra -fno-math-errno)

add_executable(slidechain-sph app/main.cpp)
target_link_libraries(slidechain-sph PRIVATE slidechain_sph)

option(SLIDECHAIN_SPH_TESTS "Build the ctest suite (needs GoogleTest)" ON)
if(SLIDECHAIN_SPH_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_library(sph_test_cases STATIC tests/cases.cpp)
  target_link_libraries(sph_test_cases PUBLIC slidechain_sph)
  foreach(t kernel neighbours rheology hydrostatic poiseuille dambreak determinism case_errors wall_guard density_check bed_friction front frames)
    add_executable(test_${t} tests/test_${t}.cpp)
    target_link_libraries(test_${t} PRIVATE sph_test_cases GTest::gtest GTest::gtest_main)
    gtest_discover_tests(test_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE;GOMP_SPINCOUNT=100000" DISCOVERY_TIMEOUT 30)
  endforeach()
  target_link_libraries(test_determinism PRIVATE nlohmann_json::nlohmann_json)  # reads metrics.json back
endif()
