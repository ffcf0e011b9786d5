// The frames of a `subscribe` (docs/live.md): every frame the output shows,
// thinned to the subscriber's rate, as the 40 parameters or as ARKit's 52
// blendshape weights with the head and eye angles (the glTF exporter's
// mapping, mien/exporter/arkit.hpp), so a client can drive its own avatar.
#pragma once
#include "mien/engine/frame.hpp"
#include "mien/live/protocol.hpp"

namespace mien::live {

// Whether tick k is one a stream of `rate` frames a second shows at tick_hz:
// the first tick of each 1/rate s (every tick when rate = tick_hz).
bool frame_due(Tick k, int rate, int tick_hz);

// {"event":"frame","id":..,"tick":k,"time":s,"values":{name: value}} with
// parameters (muscles in [0, 1], eyes and head in [-1, 1]), or with arkit
// {"weights":{eyeBlinkLeft: w, ...},"head":[yaw,pitch,roll],"eyes":[yaw,pitch]}
// (radians). Values rounded to 1e-4.
Json frame_event(const Frame& frame, int tick_hz, bool arkit, const Json& id);

}  // namespace mien::live
