// Plays markup in-process the way `mien frames` does (parse as the file
// `path`, so relative textgrid=/audio= paths resolve next to it; resolve the
// speech; play through compose::play) and keeps the script, the speech and
// every frame. Each error fails the calling test (gtest). For the suites that
// check what speech does to the frames (export, recorded speech).
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/hal/memory_frame_sink.hpp"

namespace mien::testing {

struct Take {
  script::Script script;
  compose::SpeechResult speech;
  std::vector<Frame> frames;
};

inline Take play_markup(const std::string& path, const std::string& markup) {
  Take take;
  auto parsed = script::parse_script(path, markup);
  EXPECT_TRUE(parsed.errors.empty()) << (parsed.errors.empty() ? "" : parsed.errors[0].message);
  const auto errors = compose::resolve_speech(parsed.script, {}, take.speech);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].file + ":" + std::to_string(errors[0].at.line) + ": " +
                                                           errors[0].message);
  take.script = std::move(parsed.script);
  hal::MemoryFrameSink sink;
  EXPECT_EQ(compose::play(take.script, sink).status, Status::ok);
  take.frames = std::move(sink.frames);
  return take;
}

}  // namespace mien::testing
