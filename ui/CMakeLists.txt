# The workbench widgets: Qt 6 Widgets, Qt Charts, and VTK rendered off-screen (own GL context, render thread).
find_package(Qt6 6.4 REQUIRED COMPONENTS Concurrent)
file(GLOB_RECURSE JW_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# ui/report/ is its own library (jw_report): the CLI links it without the widgets. It also
# holds comparison_data.cpp (what a comparison shows), which the view and the report share.
list(FILTER JW_UI_SOURCES EXCLUDE REGEX "/report/|/comparison_data.cpp$")
add_subdirectory(report)
add_library(jw_ui STATIC ${JW_UI_SOURCES})
target_link_libraries(jw_ui PUBLIC jw_db jw_core
  Qt6::Widgets Qt6::Charts Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Svg Qt6::Concurrent ${VTK_LIBRARIES})
set_target_properties(jw_ui PROPERTIES AUTOMOC ON)
# The application icon, as :/icons/jointwear.svg (also installed for the desktop entry).
qt_add_resources(jw_ui jw_ui_icons PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
  FILES ${PROJECT_SOURCE_DIR}/resources/icons/jointwear.svg)
vtk_module_autoinit(TARGETS jw_ui MODULES ${VTK_LIBRARIES})
target_link_libraries(jw_ui PUBLIC jw_report)
