# One QTest executable per test_*.cpp file; folders mirror the code they test.
# GUI tests share an Xvfb display started by a CTest fixture, so a plain `ctest`
# works on a machine without a display.
set(JW_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(JW_XVFB_DISPLAY ":87" CACHE STRING "X display the GUI tests' Xvfb fixture uses")

add_test(NAME xvfb_start COMMAND ${PROJECT_SOURCE_DIR}/scripts/xvfb-fixture.sh start ${JW_XVFB_DISPLAY})
add_test(NAME xvfb_stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/xvfb-fixture.sh stop ${JW_XVFB_DISPLAY})
set_tests_properties(xvfb_start PROPERTIES FIXTURES_SETUP xvfb)
set_tests_properties(xvfb_stop PROPERTIES FIXTURES_CLEANUP xvfb)

# The loop-closure tests on the clearance schemes (1 and 2) and the variations take about a
# minute each: they run in the default suite with the label "long"; the
# sanitizer build (many times slower) does not build them.

# jw_add_tests(<folder> <libs...>): every <folder>/test_*.cpp becomes a test named <folder>_<file>.
# The folder's first test precompiles the headers every test of the folder parses
# (QtTest, JSON, Eigen, and the widgets or SQL for the folders that use them); the
# others reuse it: 3-5 s of compiler time saved per test (measured on test_sweep_design,
# test_io_wear, test_sql_injection), in the Release and the sanitizer build alike.
function(jw_add_tests folder)
  set(libs ${ARGN})
  set(pch <QtTest> <nlohmann/json.hpp> <Eigen/Dense> <cmath> <string> <vector>)
  if(folder STREQUAL "ui")
    list(APPEND pch <QtWidgets> <QSqlQuery> <QTemporaryDir>)
  elseif(folder STREQUAL "db" OR folder STREQUAL "app")
    list(APPEND pch <QSqlQuery> <QTemporaryDir>)
  endif()
  set(pch_owner "")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  foreach(src ${sources})
    get_filename_component(stem ${src} NAME_WE)
    if(JW_SANITIZE AND stem MATCHES "^test_analysis_(scheme[12]|variations)")
      continue()
    endif()
    set(name ${folder}_${stem})
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${libs} Qt6::Test)
    target_compile_definitions(${name} PRIVATE
      JW_TEST_DATA_DIR="${JW_TEST_DATA_DIR}"
      JW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      JW_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
      # A test may run a smaller case of the same check under the sanitizers (5-30x slower).
      $<$<BOOL:${JW_SANITIZE}>:JW_SANITIZED=1>)
    set_target_properties(${name} PROPERTIES AUTOMOC ON RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    # AUTOMOC's mocs_compilation.cpp is empty for tests (each includes its own .moc):
    # loading the 300 MB header image there would cost more than it saves.
    set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/${name}_autogen/mocs_compilation.cpp
      PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    if(pch_owner)
      target_precompile_headers(${name} REUSE_FROM ${pch_owner})
    else()
      target_precompile_headers(${name} PRIVATE ${pch})
      set(pch_owner ${name})
    endif()
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 900)
    if(stem MATCHES "^test_analysis_(scheme[12]|variations)")
      set_tests_properties(${name} PROPERTIES LABELS long)
    endif()
    if(folder STREQUAL "ui" OR stem MATCHES "_gui$")
      set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED xvfb
        ENVIRONMENT "DISPLAY=${JW_XVFB_DISPLAY};QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1")
    endif()
  endforeach()
endfunction()

jw_add_tests(core jw_core)
jw_add_tests(db jw_db)
if(JW_BUILD_GUI)
  jw_add_tests(ui jw_ui)
  # It measures the GUI thread's longest stall during runs: alone, so that no
  # other test (at normal priority, unlike the niced run workers) starves it or Xvfb.
  set_tests_properties(ui_test_runs PROPERTIES RUN_SERIAL TRUE)
  # The wear-map images are drawn in software for reports made headless: this one runs
  # without X (offscreen, DISPLAY unset, no Xvfb), as `jointwear-cli report` over ssh would.
  set_tests_properties(ui_test_wear_images PROPERTIES FIXTURES_REQUIRED ""
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen" ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
  # Reports need no display (charts on Qt's offscreen platform, wear maps drawn in software):
  # the report test runs without the Xvfb fixture and without DISPLAY, as a headless CLI would.
  set_property(TEST ui_test_report PROPERTY FIXTURES_REQUIRED)
  set_tests_properties(ui_test_report PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
endif()
jw_add_tests(app jw_db)

# cmake --install into a scratch prefix; the installed CLI finds its studies there.
add_test(NAME app_install_prefix COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-install.sh ${CMAKE_BINARY_DIR})
