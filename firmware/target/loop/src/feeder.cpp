#include "mien/firmware/feeder.hpp"

namespace mien::firmware {

// A live source may hand a cut over while segments or movements are being
// admitted (its queue drained at each peek): the cut then goes in at this
// head too, before what follows it, instead of a tick later with everything
// queued behind it (placed for this head, late at the next).
FeedResult Feeder::admit(EngineCore& engine) {
  FeedResult r;
  const SpeechCut* cut = source_->peek_cut();
  do {
    if (cut != nullptr) {
      r.status = engine.cut_speech(*cut);
      if (!ok(r.status)) {
        r.failed_on_segment = true;
        r.failed_index = segments_;
        return r;
      }
      source_->take_cut();
    }
    if (!admit_items(engine, r)) return r;
    cut = source_->peek_cut();
  } while (cut != nullptr);
  return r;
}

bool Feeder::admit_items(EngineCore& engine, FeedResult& r) {
  for (const LipSegment* s = source_->peek_segment(); s != nullptr && s->start <= engine.lip_horizon();
       s = source_->peek_segment()) {
    r.status = engine.add_segment(*s);
    if (!ok(r.status)) {
      r.failed_index = segments_;
      r.failed_on_segment = true;
      return false;
    }
    source_->take_segment();
    ++segments_;
  }
  for (const MovementSpec* m = source_->peek_movement(); m != nullptr && m->start <= engine.next_head_tick();
       m = source_->peek_movement()) {
    r.status = engine.add_movement(*m);
    if (!ok(r.status)) {
      r.failed_index = movements_;
      return false;
    }
    source_->take_movement();
    ++movements_;
  }
  return true;
}

}  // namespace mien::firmware
