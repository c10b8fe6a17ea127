#include "core/geometry/median.h"

#include <algorithm>
#include <cassert>

namespace fx {

double nth_smallest(std::vector<double> values, std::size_t k) {
  assert(k < values.size());
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

double median(std::vector<double> values) {
  const std::size_t middle = values.size() / 2;
  return nth_smallest(std::move(values), middle);
}

}  // namespace fx
