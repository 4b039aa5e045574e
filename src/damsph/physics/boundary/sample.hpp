// What the geometry (geometry/setup.cpp) knows about one wall particle; each
// wall model keeps the part it needs (boundary/*.hpp, set_up).
#pragma once

#include "damsph/core/types.hpp"

namespace damsph {

template <int Dim>
struct WallSample {
  Vec<Dim> normal{};  // outward unit normal of a surface sample (into the fluid)
  Real window = 0;    // tangential spacing of its row, m
  Real weight = 1;    // partition weight of its window
  Vec<Dim> ghost{};   // from the particle to its mirror through the wall, m
};

}  // namespace damsph
