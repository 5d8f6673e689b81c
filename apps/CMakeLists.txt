# apps::common — shared CLI, CSV, file (atomic writes), mesh and image I/O for the programs.
daylight_add_library(apps_common apps::common "${CMAKE_CURRENT_SOURCE_DIR}/common/src" "${CMAKE_CURRENT_SOURCE_DIR}/common/include")
daylight_link(apps_common
  PUBLIC daylight::core daylight::transfer daylight::pipeline render::tone CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE OpenEXR::OpenEXR Imath::Imath TinyGLTF::TinyGLTF Stb::Stb)

# The `daylight` program: one subcommand per apps/daylight/cmd_*.cpp (each registers itself).
# Subcommands that need OpenGL live in cmd_gl_*.cpp and are built only with DAYLIGHT_BUILD_GL.
file(GLOB DAYLIGHT_CMD_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/daylight/*.cpp")
if(NOT DAYLIGHT_BUILD_GL)
  list(FILTER DAYLIGHT_CMD_SOURCES EXCLUDE REGEX "/cmd_gl_[^/]*\\.cpp$")
endif()
add_executable(daylight_app ${DAYLIGHT_CMD_SOURCES})
set_target_properties(daylight_app PROPERTIES OUTPUT_NAME daylight)
target_link_libraries(daylight_app PRIVATE apps::common daylight::core daylight::transfer render::tone
                      daylight::warnings)
target_compile_definitions(daylight_app PRIVATE DAYLIGHT_EXAMPLE_DIR="${DAYLIGHT_REFERENCES_DIR}/scenes")
if(DAYLIGHT_BUILD_GL)
  target_link_libraries(daylight_app PRIVATE render::gl)
  target_compile_definitions(daylight_app PRIVATE DAYLIGHT_HAVE_GL=1)
endif()
