#include "nova/track/pair_scorer.hpp"

#include <algorithm>

namespace nova {

std::size_t GateMask::count() const {
  return static_cast<std::size_t>(std::count(allowed.begin(), allowed.end(), std::uint8_t{1}));
}

void PairScores::reset(int r, int c) {
  rows = r;
  cols = c;
  p.assign(static_cast<std::size_t>(r) * c, 0.0f);
  evaluated.assign(static_cast<std::size_t>(r) * c, 0);
  has_reference = false;
  has_confidence = false;
  birth_vetoed.clear();
}

}  // namespace nova
