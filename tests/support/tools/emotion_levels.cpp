// Prints the fuzzy emotion system's muscle levels over intensity as TSV
// (intensity, emotion, parameter, level) for docs/emotion.md's picture:
//   build/host/bin/mien_emotion_levels | python3 scripts/plot-emotion-levels > docs/images/emotion-levels.svg
#include <cstdio>

#include "mien/script/emotion.hpp"

int main() {
  using namespace mien;
  using namespace mien::script;
  std::printf("intensity\temotion\tparameter\tlevel\n");
  for (std::size_t e = 0; e < kEmotionCount; ++e)
    for (int i = 0; i <= 20; ++i) {
      EmotionIntensities v{};
      v[e] = i / 20.0;
      const auto t = emotion_targets(v);
      for (std::size_t p = 0; p < kMuscleParamCount; ++p)
        if (kParamInfo[p].side != Side::right) std::printf("%.2f\t%s\t%s\t%.4f\n", i / 20.0, kEmotionNames[e], kParamInfo[p].name, t[p]);
    }
}
