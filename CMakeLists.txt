cmake_minimum_required(VERSION 3.25)
# C is enabled as well as CXX: Debian's VTK config needs MPI::MPI_C.
project(JointWear VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Clearance spherical joint dynamics and wear workbench")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(JW_BUILD_TESTS "Build the tests" ON)
option(JW_BUILD_GUI "Build the Qt/VTK workbench" ON)
option(JW_SANITIZE "Build with AddressSanitizer + UBSan" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(JW_SANITIZE)
  # ASan + UBSan, sized for CI on two cores (scripts/ci-sanitizers.sh; measured
  # costs there). Left out, each for a multiple of the run time on the Eigen
  # code: ASan's use-after-scope (about 3x), UBSan's null (a null dereference
  # still stops with ASan's SEGV report) and pointer-overflow checks, and in the
  # engine library (jw_core) UBSan's alignment check (about 2x; the readers
  # there are fuzzed with it, scripts/ci-fuzz.sh). Kept: heap/stack/global
  # overflows, use-after-free, double free, leaks, signed overflow, shifts,
  # bounds, vptr, bool/enum loads, missing returns.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,pointer-overflow
                      -fno-sanitize-address-use-after-scope -fno-omit-frame-pointer
                      "$<$<STREQUAL:$<TARGET_PROPERTY:NAME>,jw_core>:-fno-sanitize=alignment>")
  add_link_options(-fsanitize=address,undefined)
  # Every executable gets a dlclose() that unloads nothing (tests/sanitizer_dlclose.c):
  # third-party modules closed before LeakSanitizer's exit-time check (Mesa's driver,
  # OpenMPI's components) stay mapped, so it scans their globals and names their
  # frames; otherwise their leaks show as "<unknown module>", beyond tests/lsan.supp.
  add_library(jw_sanitizer_dlclose OBJECT tests/sanitizer_dlclose.c)
  link_libraries("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:jw_sanitizer_dlclose>")
  add_link_options("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--export-dynamic-symbol=dlclose>")
  # A cheap instrumented build: -O1 and line tables only (-g1) replace the build
  # type's -O2/-O3 and -g (NDEBUG kept, as in Release); reports still name
  # function, file and line (inlined frames are folded into their caller).
  # Debug keeps its own flags.
  if(CMAKE_BUILD_TYPE AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
    string(TOUPPER "${CMAKE_BUILD_TYPE}" jw_build_type)
    set(CMAKE_C_FLAGS_${jw_build_type} "-O1 -g1 -DNDEBUG")
    set(CMAKE_CXX_FLAGS_${jw_build_type} "-O1 -g1 -DNDEBUG")
  endif()
endif()

configure_file(core/version.h.in ${CMAKE_BINARY_DIR}/generated/jw/version.h @ONLY)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Sql Test)
if(JW_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Gui Widgets Charts OpenGL OpenGLWidgets Svg)
  find_package(MPI COMPONENTS C)
  # Explicit components only: Debian's VTK GUISupportQt module is built on Qt 5.
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor RenderingCore RenderingOpenGL2
    InteractionStyle FiltersSources FiltersCore FiltersGeneral RenderingAnnotation
    RenderingFreeType IOImage)
endif()

set(CMAKE_AUTOMOC OFF)
add_subdirectory(core)
add_subdirectory(db)
if(JW_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
include(cmake/JointWearInstall.cmake)

if(JW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
