// `mien render FILE -o DIR --stills`: one labelled still of the face per
// event of the script (each EMOTIONDISPLAY, MOVEMENT, CONVSIGNAL, BLINK or
// PHONEME tag) at its apex, DIR/still_NN_TAG.png, and DIR/sheet.png with all
// of them. The apex of a movement tag is the middle of the plateau (between
// onset and offset) of its strongest movement; of a PHONEME, the middle of
// its utterance. A script without events: one line, exit 2, nothing written.
#pragma once
#include <ostream>
#include <string>

namespace mien::cli {

struct StillsOptions {
  std::string file, dir;
  int width = 640, height = 480;
};

int render_stills(const StillsOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mien::cli
