// merge.h -- the PCL-free half of the lccp segmenter: joining the convex segments of one
// Euclidean component into object clusters.
#pragma once

#include <vector>

#include "primgrasp/cloud.h"

namespace primgrasp::lccp {

// `component`: indices into `cloud` (one Euclidean component); `segment`: per entry of
// `component`, its convex segment (>= 0) or -1 when it has none. Points without a segment take
// the segment of their nearest point with one within `contact_radius` (m), repeated until none
// changes; the rest join the largest segment. Then, smallest first, each segment of fewer than
// `min_points` points joins the segment it has most contact pairs with (points within
// `contact_radius` of each other); one without contact stays. Appends the resulting clusters
// (indices into `cloud`) to `out`.
void merge_segments(const PointCloud& cloud, const std::vector<int>& component,
                    std::vector<int>& segment, double contact_radius, int min_points,
                    std::vector<std::vector<int>>& out);

}  // namespace primgrasp::lccp
