# The project database (SQLite through Qt SQL). No widgets.
file(GLOB_RECURSE JW_DB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jw_db STATIC ${JW_DB_SOURCES})
# Schema steps and the default study are compiled in, as :/schema/NNN_*.sql and :/studies/*.json.
file(GLOB JW_RESOURCE_FILES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/resources/schema/*.sql
     ${PROJECT_SOURCE_DIR}/resources/studies/*.json)
qt_add_resources(jw_db jw_db_resources
  PREFIX "/"
  BASE ${PROJECT_SOURCE_DIR}/resources
  FILES ${JW_RESOURCE_FILES})
# SQLite itself (Debian's libsqlite3, the one Qt's QSQLITE plugin is linked
# with) for its defensive mode, which has no SQL form (db/schema_check.cpp).
find_package(SQLite3 REQUIRED)
target_link_libraries(jw_db PUBLIC jw_core Qt6::Core Qt6::Sql PRIVATE SQLite::SQLite3)
set_target_properties(jw_db PROPERTIES AUTOMOC ON)
