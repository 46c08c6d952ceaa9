# Two executables: the workbench (GUI) and the headless command-line tool.
file(GLOB JW_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM JW_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_mpi.cpp)
add_executable(jointwear-cli ${JW_CLI_SOURCES})
target_link_libraries(jointwear-cli PRIVATE jw_db jw_core nlohmann_json::nlohmann_json Qt6::Core)
# sweep --mpi (app/cli/sweep_mpi.cpp); MPI_Init is called only with --mpi. Optional:
# without MPI (JW_WITH_MPI=OFF or no MPI found) `sweep --mpi` exits 1 saying so.
option(JW_WITH_MPI "Build jointwear-cli sweep --mpi (needs an MPI, e.g. libopenmpi-dev)" ON)
if(JW_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(JW_WITH_MPI AND MPI_C_FOUND)
  target_sources(jointwear-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_mpi.cpp)
  target_compile_definitions(jointwear-cli PRIVATE JW_HAVE_MPI=1)
  target_link_libraries(jointwear-cli PRIVATE MPI::MPI_C)
else()
  message(STATUS "jointwear-cli: built without MPI (sweep --mpi unavailable)")
endif()

# `report` (app/cli_report/): only with the GUI libraries (Qt Charts, VTK).
if(JW_BUILD_GUI)
  target_sources(jointwear-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli_report/cmd_report.cpp)
  target_include_directories(jointwear-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(jointwear-cli PRIVATE jw_report)
  vtk_module_autoinit(TARGETS jointwear-cli MODULES ${VTK_LIBRARIES})
endif()

if(JW_BUILD_GUI)
  add_executable(jointwear gui_main.cpp)
  target_link_libraries(jointwear PRIVATE jw_ui)
  vtk_module_autoinit(TARGETS jointwear MODULES ${VTK_LIBRARIES})
endif()
