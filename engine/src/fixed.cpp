#include "mien/engine/fixed.hpp"

namespace mien {

// exp2_q14 is inline (fixed.hpp); its exact points, checked where it is built.
static_assert(exp2_q14(0) == kOne);
static_assert(exp2_q14(kRatioOne) == 2 * kOne);
static_assert(exp2_q14(2 * kRatioOne) == 4 * kOne);
static_assert(exp2_q14(3 * kRatioOne) == 4 * kOne);  // clamped to the domain
static_assert(exp2_q14(-kRatioOne) == kOne / 2);
static_assert(phi_onset(0) == 0 && phi_onset(kRatioOne) == kOne && phi_offset(0) == kOne);

}  // namespace mien
