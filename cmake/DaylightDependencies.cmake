# Imported targets for the project's dependencies (Debian 12 packages; see .ci/debian-packages.txt).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# GeographicLib 2.1.2 on Debian ships no CMake package: wrap its pkg-config file.
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib>=2)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib ALIAS PkgConfig::GEOGRAPHICLIB)
endif()

find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

# Embree 3's target is plain `embree`: give it a namespaced alias.
find_package(TBB CONFIG REQUIRED)
find_package(embree 3 REQUIRED)
if(NOT TARGET Embree::Embree)
  add_library(Embree::Embree INTERFACE IMPORTED)
  target_link_libraries(Embree::Embree INTERFACE embree)
endif()

find_package(Imath 3 CONFIG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG QUIET)
if(NOT TARGET TinyGLTF::TinyGLTF)
  find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
  add_library(TinyGLTF::TinyGLTF INTERFACE IMPORTED)
  target_include_directories(TinyGLTF::TinyGLTF INTERFACE "${TINYGLTF_INCLUDE_DIR}")
endif()
# Debian compiles the stb implementations into libstb.so: never define STB_*_IMPLEMENTATION.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(NOT TARGET Stb::Stb)
  add_library(Stb::Stb ALIAS PkgConfig::STB)
endif()

if(DAYLIGHT_BUILD_GL)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(glfw3 3.3 REQUIRED)
endif()

if(DAYLIGHT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  find_package(Boost 1.74 REQUIRED)          # Boost.Math: independent oracle for the SH tests
endif()
if(DAYLIGHT_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()
