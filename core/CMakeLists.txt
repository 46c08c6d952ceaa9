# The engine: physics, study files, measured-data parsing and signal processing.
# No Qt here, ever: only the standard library, Eigen and numerical libraries.
file(GLOB_RECURSE JW_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jw_core STATIC ${JW_CORE_SOURCES})
target_include_directories(jw_core PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jw_core PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(jw_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Measured-data import: fast_float (header only, Debian libfast-float-dev) and
# libmatio for MATLAB .mat files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
target_link_libraries(jw_core PUBLIC PkgConfig::MATIO)

# Measured-data analysis (core/analysis/): FFTW (Debian libfftw3-dev) for the
# residual spectra, Ceres (libceres-dev) for the effect fits.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Ceres REQUIRED)
target_link_libraries(jw_core PUBLIC PkgConfig::FFTW3 Ceres::ceres)
