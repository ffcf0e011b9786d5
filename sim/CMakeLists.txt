# The host simulator: face mesh and muscles (mesh/), deformation (deform/),
# software rasterizer (raster/), PNG/video/plot output (media/) and the live
# window (window/), board previews (preview/: LED modules, servo gauges). Depends on engine and hal only.
find_path(MIEN_GLM_INCLUDE_DIR glm/glm.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
# pkg-config finds the target's libpng in cross builds too (multiarch).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

# The muscle geometry is data: sim/mesh/muscles.txt, compiled in as text
# (re-configured when it changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mesh/muscles.txt)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/mesh/muscles.txt MIEN_MUSCLE_TEXT)
configure_file(mesh/muscle_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/muscle_text.cpp @ONLY)

# Floating point must round the same on every architecture: no fused
# multiply-add contraction (GCC's ISO mode already keeps it off; clang and
# GNU modes do not).
set(MIEN_SIM_FP -ffp-contract=off)

add_library(mien_sim STATIC
  mesh/face_mesh.cpp
  mesh/face_skin.cpp
  mesh/face_eyes.cpp
  mesh/face_mouth.cpp
  mesh/muscle_file.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/muscle_text.cpp
  deform/face_deformer.cpp
  deform/morph_targets.cpp
  raster/image.cpp
  raster/rasterizer.cpp
  raster/face_renderer.cpp
  media/png.cpp
  media/png_pool.cpp
  media/bitmap_font.cpp
  media/contact_sheet.cpp
  media/plot.cpp
  media/video.cpp
  media/video_pipe.cpp
  preview/led_preview.cpp
  preview/servo_preview.cpp
)
target_include_directories(mien_sim PUBLIC include)
target_include_directories(mien_sim SYSTEM PUBLIC ${MIEN_GLM_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(mien_sim PUBLIC mien_engine mien_hal mien_hal_sim Threads::Threads PRIVATE mien_warnings mien_hal_file PkgConfig::LIBPNG)
target_compile_options(mien_sim PRIVATE ${MIEN_SIM_FP})

# The live window: SDL2. Required on the host; a cross build without the
# target's SDL2 builds everything else.
if(CMAKE_CROSSCOMPILING)
  pkg_check_modules(SDL2 IMPORTED_TARGET sdl2)
else()
  pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
endif()
if(SDL2_FOUND)
  add_library(mien_sim_window STATIC window/live_window.cpp)
  target_link_libraries(mien_sim_window PUBLIC mien_sim PRIVATE mien_warnings PkgConfig::SDL2)
  target_compile_options(mien_sim_window PRIVATE ${MIEN_SIM_FP})
endif()
