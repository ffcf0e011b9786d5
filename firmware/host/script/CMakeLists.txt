# Reading a script: the paper's markup (pugixml), seconds, parameter names,
# the source map, the plan builder, and the tag vocabularies a reader needs
# (the emotion rules of EMOTIONDISPLAY, the signal shapes of CONVSIGNAL/HEAD).
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
add_library(mien_script STATIC
  src/markup.cpp src/seconds.cpp src/names.cpp src/source_map.cpp src/plan_builder.cpp
  src/emotion.cpp src/signals.cpp
  src/markup/element_reader.cpp src/markup/timing.cpp src/markup/signal_attributes.cpp
  src/markup/config_tag.cpp src/markup/movement_tag.cpp src/markup/emotion_display_tag.cpp
  src/markup/phoneme_tag.cpp src/markup/blink_tag.cpp src/markup/convsignal_tag.cpp
  src/markup/gaze_tag.cpp src/markup/head_tag.cpp)
target_include_directories(mien_script PUBLIC include PRIVATE src)
target_link_libraries(mien_script PUBLIC mien_firmware mien_base PRIVATE mien_warnings mien_hal_file PkgConfig::PUGIXML)
