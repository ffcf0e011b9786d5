// The head's silhouette as data: at each height, the half-width and the
// front and back depths of its cross-section (head units, 1 ≈ 10 cm).
// Features (nose, lips, eye sockets ...) are sculpted on top of it in
// face_skin.cpp.
#pragma once

namespace mien::sim::profile {

struct Key {
  double y;           // height; keys run from the crown down the neck
  double half_width;  // x extent at this height
  double front;       // +z extent (face side)
  double back;        // −z extent (back of the head)
};

// Crown (a pole) to the bottom of the neck. Heights strictly decreasing.
inline constexpr Key kKeys[] = {
    {1.22, 0.00, 0.00, 0.00},  {1.20, 0.24, 0.22, 0.26},  {1.15, 0.44, 0.42, 0.50},
    {1.05, 0.61, 0.60, 0.70},  {0.90, 0.72, 0.74, 0.85},  {0.70, 0.79, 0.83, 0.94},
    {0.45, 0.82, 0.87, 0.98},  {0.20, 0.82, 0.88, 0.97},  {-0.05, 0.80, 0.86, 0.90},
    {-0.30, 0.77, 0.85, 0.78}, {-0.52, 0.71, 0.84, 0.66}, {-0.72, 0.62, 0.81, 0.56},
    {-0.88, 0.49, 0.75, 0.52}, {-0.98, 0.40, 0.66, 0.51}, {-1.04, 0.42, 0.52, 0.51},
    {-1.10, 0.47, 0.42, 0.52}, {-1.25, 0.52, 0.40, 0.53}, {-1.60, 0.56, 0.44, 0.56},
    {-2.30, 0.66, 0.50, 0.62},
};

inline constexpr int kKeyCount = static_cast<int>(sizeof kKeys / sizeof kKeys[0]);

}  // namespace mien::sim::profile
