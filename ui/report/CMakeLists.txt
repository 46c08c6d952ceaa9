# Reports (PDF, HTML, CSV) of a stored comparison: Qt Widgets/Charts/Svg for the
# charts; the wear-map images are drawn in software into QImages (wear_render.cpp:
# no X display, works with QT_QPA_PLATFORM=offscreen). VTK only for the colour
# table the workbench's 3D view shares (wear_colours.cpp). Used by the workbench
# (through jw_ui) and by `jointwear-cli report` (without the rest of jw_ui).
file(GLOB JW_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(APPEND JW_REPORT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../comparison_data.cpp)
add_library(jw_report STATIC ${JW_REPORT_SOURCES})
target_link_libraries(jw_report PUBLIC jw_db jw_core Qt6::Gui Qt6::Widgets Qt6::Charts Qt6::Svg ${VTK_LIBRARIES})
set_target_properties(jw_report PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS jw_report MODULES ${VTK_LIBRARIES})
