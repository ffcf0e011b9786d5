// Random but valid mien scripts (docs/markup.md) for the soak test, one
// chunk at a time: every chunk is a whole script of its own (times from 0),
// so an hour of them stays bounded in memory and a failing chunk can be
// played again on its own (`mien_soak --replay FILE`). Chunk i of a run is a
// function of (run seed, i) only: the same seed gives the same hour on every
// machine (the generator draws from the engine's PCG32, never from the
// standard library's distributions, whose results differ between vendors).
//
// A chunk uses all six channels: overlapping movements and emotion displays
// (two at a time at most per channel, so the engine's five slots suffice),
// blinks, conversational signals, gaze, head movements and lexemes, speech
// as phones= strings and TextGrids with a word tier (whose punctuation
// drives the automatic conversational signals), optionally espeak-ng text;
// the generators (random blinks, idle gaze, head drift) on.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mien/engine/channel.hpp"
#include "mien/engine/engine.hpp"

namespace mien::soak {

struct GeneratorOptions {
  int chunk_ticks = 3000;      // 30 s at 100 Hz
  bool espeak = false;         // also text= utterances (espeak-ng: not repeatable within one process)
  bool textgrids = true;       // textgrid= utterances (files written beside the script)
};

struct GeneratedFile {
  std::string name;     // relative to the script
  std::string content;
};

struct GeneratedChunk {
  std::string script;                // the markup
  std::vector<GeneratedFile> files;  // the TextGrids it names
};

class ScriptGenerator {
 public:
  ScriptGenerator(std::uint64_t run_seed, const GeneratorOptions& options);

  // Chunk `index` of the run; its file names start with `stem`.
  GeneratedChunk chunk(std::size_t index, const std::string& stem) const;

  // The channel priority of the whole run (every chunk's CONFIG has it: one
  // engine plays them all): the default for seeds divisible by 4, else a
  // permutation drawn from the seed.
  const Priority& priority() const { return priority_; }
  // The conflict resolution of the whole run (in every chunk's CONFIG, as
  // the priority): the paper's rule for seeds divisible by 3, else the
  // default graded one, so that both are soaked, in every priority (seeds
  // mod 4 and mod 3 meet in every combination over 12 seeds).
  Resolution resolution() const { return resolution_; }

 private:
  std::uint64_t seed_;
  GeneratorOptions options_;
  Priority priority_;
  Resolution resolution_;
};

}  // namespace mien::soak
