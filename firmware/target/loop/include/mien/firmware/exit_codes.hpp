// The process exit statuses of every mien program (the `mien` CLI and the
// bare-metal cue player, whose main's return is qemu's exit status), defined
// once. Freestanding: the player includes it.
#pragma once

namespace mien::firmware {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // could not write, or an internal error
inline constexpr int kExitBadInput = 2;       // one FILE:LINE:COL: error: line per problem on stderr, nothing written
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it (`mien stream` stopped by Ctrl-C)

}  // namespace mien::firmware
