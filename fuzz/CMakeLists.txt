# libFuzzer targets for the importers (rig CSV, wear measurement, .mat) and the
# study-JSON reader. A separate CMake project, built with clang only:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#   cmake --build build-fuzz -j2
#   build-fuzz/fuzz_rig_csv -max_total_time=60 build-fuzz/corpus/rig_csv fuzz/corpus/rig_csv
# scripts/ci-fuzz.sh does all of this. The engine sources (core/, plain C++) are
# compiled with coverage instrumentation and ASan + UBSan; no Qt is involved.
cmake_minimum_required(VERSION 3.25)
project(JointWearFuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer targets need clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
get_filename_component(JW_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

set(JW_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(${JW_FUZZ_SAN} -fsanitize=fuzzer-no-link)
add_link_options(${JW_FUZZ_SAN})

configure_file(${JW_ROOT}/core/version.h.in ${CMAKE_BINARY_DIR}/generated/jw/version.h @ONLY)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

# The parts of the engine the readers use (core/io, core/study and what they
# call), instrumented; the physics is not compiled, to keep the build short.
file(GLOB JW_CORE_SOURCES CONFIGURE_DEPENDS ${JW_ROOT}/core/io/*.cpp ${JW_ROOT}/core/study/*.cpp
     ${JW_ROOT}/core/signal/*.cpp ${JW_ROOT}/core/contact/*.cpp ${JW_ROOT}/core/multibody/*.cpp)
add_library(jw_core_fuzz STATIC ${JW_CORE_SOURCES})
target_include_directories(jw_core_fuzz PUBLIC ${JW_ROOT} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jw_core_fuzz PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json
                      Threads::Threads PkgConfig::MATIO)

foreach(t rig_csv wear study_json mat)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE jw_core_fuzz)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
