# Two executables: the workbench (GUI) and the headless command-line tool.
file(GLOB JW_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(jointwear-cli ${JW_CLI_SOURCES})
target_link_libraries(jointwear-cli PRIVATE jw_db jw_core)
target_compile_definitions(jointwear-cli PRIVATE JW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# sweep --mpi (app/cli/sweep_mpi.cpp); MPI_Init is called only with --mpi.
find_package(MPI REQUIRED COMPONENTS C)
target_link_libraries(jointwear-cli PRIVATE MPI::MPI_C)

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
