# daylight::pipeline — the daylight study and the annual run as library functions: transfer → skies →
# illuminance → metrics, on library types (SceneGeometry, sample points, location, instants or weather
# hours, SkySpec, settings). No file I/O and no CLI: the programs (apps/) read and write, a scripting
# binding can call the same code. Links core and transfer; never includes Embree headers itself
# (tests/unit/layering_test.cpp).
daylight_add_library(daylight_pipeline daylight::pipeline "${CMAKE_CURRENT_SOURCE_DIR}/src" "${CMAKE_CURRENT_SOURCE_DIR}/include")
daylight_link(daylight_pipeline PUBLIC daylight::core daylight::transfer PRIVATE TBB::tbb Threads::Threads)
