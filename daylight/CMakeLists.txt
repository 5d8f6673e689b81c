# daylight::core — time, sun, skies, zenith luminance, SH, transfer data types.
# Links only GeographicLib and GLM; never includes GL, GLFW, EGL, Embree or OpenEXR headers
# (tests/unit/layering_test.cpp checks this).
daylight_add_library(daylight_core daylight::core "${CMAKE_CURRENT_SOURCE_DIR}/src" "${CMAKE_CURRENT_SOURCE_DIR}/include")
daylight_link(daylight_core PUBLIC GeographicLib::GeographicLib glm::glm)
target_compile_definitions(daylight_core PUBLIC DAYLIGHT_VERSION="${PROJECT_VERSION}")

add_subdirectory(transfer)
add_subdirectory(pipeline)
