# mien_export: frames -> Live Link Face CSV, ARKit JSON, glTF morph-target
# animation, Oculus visemes (hosted; docs/export.md). Depends on the engine's
# frame and viseme types only.
add_library(mien_export STATIC
  src/arkit.cpp
  src/builtin_face_plate.cpp
  src/gltf.cpp
  src/mapping.cpp
  src/oculus.cpp
  src/text_formats.cpp
)
add_library(mien::export ALIAS mien_export)
target_include_directories(mien_export PUBLIC include PRIVATE src)
target_link_libraries(mien_export PUBLIC mien_engine)
target_compile_features(mien_export PUBLIC cxx_std_20)
target_link_libraries(mien_export PRIVATE mien_warnings)
