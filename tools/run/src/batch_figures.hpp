#pragma once
// The report's PNG figures, drawn with the plot module of tools/viz (OpenCV): success rate by
// category with the 95 % Wilson intervals as whiskers, and the time-to-grasp histogram.
#include <string>
#include <vector>

#include "batch_report.hpp"

namespace quadsag::run {

// Horizontal bars, one per category (and one for all runs), rate in %, whiskers the interval.
bool DrawSuccessByCategory(const BatchStats& stats, const std::string& png, std::string* error);
// Runs per bin of t_grasped (s of sim time) over the grasped runs, the median marked.
bool DrawTimeToGrasp(const std::vector<BatchRow>& rows, const std::string& png, std::string* error);

}  // namespace quadsag::run
