# Hosted services for PCs and Linux boards (exceptions, heap and the OS are
# fine here; never in target/). Each room is one library with one include
# root whose paths equal its namespaces (mien/script/ is mien::script).
find_package(PkgConfig REQUIRED)

# base: the hosted diagnostic and Expected<T> (docs/errors.md), ASCII text
# helpers, did-you-mean, text encodings. Header only; namespace mien.
add_library(mien_base INTERFACE)
target_include_directories(mien_base INTERFACE base/include)
target_link_libraries(mien_base INTERFACE mien_engine)

add_subdirectory(speech)   # espeak-ng, visemes, phones, TextGrid, Rhubarb, WAV
add_subdirectory(script)   # markup readers, seconds, names, source map, plan builder
add_subdirectory(compose)  # speech plan, auto signals, generators, rehearsal, cue encoder, sessions
add_subdirectory(rig)      # board files and everything that turns one into a frame sink
add_subdirectory(export)   # ARKit / Live Link / glTF / Oculus visemes
add_subdirectory(live)     # the live session: protocol, session, runners (mien serve)
