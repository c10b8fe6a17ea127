// facexfer — medians and order statistics of a list of numbers.
#pragma once

#include <cstddef>
#include <vector>

namespace fx {

//! The value of rank k (0-based: the (k+1)-th smallest) of `values`. Precondition: k < size.
double nth_smallest(std::vector<double> values, std::size_t k);

//! The value of rank size/2: the median, the upper of the two middle values for an even count.
//! Precondition: `values` is not empty.
double median(std::vector<double> values);

}  // namespace fx
