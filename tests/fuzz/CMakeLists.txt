# libFuzzer targets, one per parser or decoder of untrusted bytes (files, cues, HID reports),
# each an executable fuzz_<input> with its seed corpus in tests/fuzz/<input>/
# and the inputs of past findings in tests/fuzz/regressions/<input>/.
# Clang only (libFuzzer is clang's): built in the host-clang preset.
# `scripts/fuzz [SECONDS]` runs them all; ctest runs each for a few seconds
# (fuzz.<input>) and every regression input once (fuzz.<input>.regressions).
# docs/reliability.md says what each covers.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  return()
endif()

# Coverage for libFuzzer, ASan and UBSan (every UB report is fatal).
set(MIEN_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# The parsers live in the project's libraries, which host-clang builds for
# its determinism check without instrumentation (libFuzzer would see no
# coverage in them, ASan no bad access). Each library below gets a twin,
# fuzz_twin_<library>: the same sources, include directories, options and
# dependencies (the dependencies' twins where they have one), compiled with
# MIEN_FUZZ_FLAGS. The twins are built only as the fuzz targets' dependencies.
set(MIEN_FUZZ_TWINS mien_engine mien_hal mien_firmware_loop mien_firmware mien_cue mien_base mien_hal_file
                    mien_speech mien_script mien_compose mien_rig mien_hal_hid_protocol)

# out = the list with every twinned library (plain or inside $<LINK_ONLY:>) replaced by its twin.
function(mien_fuzz_twin_names out)
  set(result)
  foreach(item IN LISTS ARGN)
    foreach(lib IN LISTS MIEN_FUZZ_TWINS)
      if(item STREQUAL lib)
        set(item fuzz_twin_${lib})
      elseif(item STREQUAL "$<LINK_ONLY:${lib}>")
        set(item "$<LINK_ONLY:fuzz_twin_${lib}>")
      endif()
    endforeach()
    list(APPEND result "${item}")
  endforeach()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

function(mien_fuzz_twin lib)
  set(twin fuzz_twin_${lib})
  get_target_property(type ${lib} TYPE)
  get_target_property(iface_includes ${lib} INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(iface_libs ${lib} INTERFACE_LINK_LIBRARIES)
  if(type STREQUAL "INTERFACE_LIBRARY")
    add_library(${twin} INTERFACE)
  else()
    get_target_property(dir ${lib} SOURCE_DIR)
    get_target_property(sources ${lib} SOURCES)
    list(TRANSFORM sources PREPEND "${dir}/" REGEX "^[^/]")
    add_library(${twin} STATIC EXCLUDE_FROM_ALL ${sources})
    foreach(prop INCLUDE_DIRECTORIES COMPILE_OPTIONS COMPILE_DEFINITIONS COMPILE_FEATURES)
      get_target_property(value ${lib} ${prop})
      if(value)
        set_property(TARGET ${twin} PROPERTY ${prop} "${value}")
      endif()
    endforeach()
    get_target_property(libs ${lib} LINK_LIBRARIES)
    if(libs)
      mien_fuzz_twin_names(libs ${libs})
      set_property(TARGET ${twin} PROPERTY LINK_LIBRARIES "${libs}")
    endif()
    target_compile_options(${twin} PRIVATE ${MIEN_FUZZ_FLAGS})
  endif()
  if(iface_includes)
    set_property(TARGET ${twin} PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${iface_includes}")
  endif()
  if(iface_libs)
    mien_fuzz_twin_names(iface_libs ${iface_libs})
    set_property(TARGET ${twin} PROPERTY INTERFACE_LINK_LIBRARIES "${iface_libs}")
  endif()
endfunction()

# Imported targets are local to the folder that found them (pkg-config's
# in firmware/host/script and rig, nlohmann-json's in speech): the twins'
# private dependencies are found here again.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(nlohmann_json 3 CONFIG REQUIRED)  # mien_speech's JSON reader (a config package's target is as local)

foreach(lib IN LISTS MIEN_FUZZ_TWINS)
  mien_fuzz_twin(${lib})
endforeach()

# The short runs of ctest (fuzz.<input>): seconds per target. scripts/fuzz
# runs longer (its argument, default 60 s).
set(MIEN_FUZZ_CTEST_SECONDS 2 CACHE STRING "seconds each fuzz target runs in ctest")

# mien_add_fuzz_target(<input> SOURCES ... LIBS ...): fuzz_<input> from
# fuzz_<input>.cpp (and SOURCES), linked with the twins of LIBS; the ctest
# run on a scratch copy of tests/fuzz/<input>/ and the regression inputs.
function(mien_add_fuzz_target input)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(target fuzz_${input})
  mien_fuzz_twin_names(libs ${ARG_LIBS})
  add_executable(${target} fuzz_${input}.cpp ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${ARG_INCLUDES})
  target_link_libraries(${target} PRIVATE mien_warnings ${libs})
  target_compile_options(${target} PRIVATE ${MIEN_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/${input})
  add_test(NAME fuzz.${input}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-target.sh $<TARGET_FILE:${target}> ${seeds}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${input} ${MIEN_FUZZ_CTEST_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${input})
  set_tests_properties(fuzz.${input} PROPERTIES LABELS "fuzz" TIMEOUT 120)

  # libFuzzer runs each file named on its command line once.
  file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${input}/*)
  if(regressions)
    add_test(NAME fuzz.${input}.regressions COMMAND ${target} -runs=1 ${regressions})
    set_tests_properties(fuzz.${input}.regressions PROPERTIES LABELS "fuzz" TIMEOUT 120)
  endif()
endfunction()

# The paper's markup: parse, phones= speech, generated movements, rehearsal,
# play; then compiled to a cue and played again.
mien_add_fuzz_target(markup SOURCES ../engine/fatal_hook.cpp LIBS mien_compose mien_hal_file)
# Praat TextGrids (long and short text, UTF-8 and UTF-16).
mien_add_fuzz_target(textgrid LIBS mien_speech)
# Rhubarb Lip Sync cues: JSON and TSV.
mien_add_fuzz_target(rhubarb LIBS mien_speech)
# phones="MNEMONIC:MS ..." strings.
mien_add_fuzz_target(phones LIBS mien_speech)
# IPA phoneme strings -> visemes (TextGrid labels, espeak-ng's phonemes).
mien_add_fuzz_target(ipa LIBS mien_speech)
# WAV files (audio= recordings).
mien_add_fuzz_target(wav LIBS mien_speech)
# Board files (TOML).
mien_add_fuzz_target(board LIBS mien_rig mien_firmware)
# Time values ("1.5", "1500ms") of the markup and the CLI's --from/--to.
mien_add_fuzz_target(seconds LIBS mien_compose SOURCES ../engine/fatal_hook.cpp)
# Compiled cues: decoder, plan source and the tick loop through the engine.
mien_add_fuzz_target(cue SOURCES ../engine/fatal_hook.cpp LIBS mien_cue mien_firmware)
# HID reports: output, input and feature decoders (the body is shared with
# the deterministic gtest in tests/hal).
mien_add_fuzz_target(hid_report LIBS mien_hal_hid_protocol INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../hal)
