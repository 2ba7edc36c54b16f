// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file tvBenchRunTable.h
 * @brief tetra-bench's figures as Markdown: the table `./run bench` writes and the README
 *        shows (one row per scene and method), and the choice between it and the stability
 *        suite's failure table.
 */
#ifndef tvBenchRunTable_h
#define tvBenchRunTable_h

#include "tvJson.h"

#include <string>

namespace tv
{

/**
 * One row per scene and method: status, ms per frame, first frame, TF change, tets per
 * second, rmse, max_abs, nan_pixels, GPU bytes per tet, and the ratios of ms per frame and
 * rmse to vtk-projected-tetra's on the same scene (when it ran). Then one line per method that
 * did not run (status and reason). The machine block of the JSON heads the table.
 */
std::string RunMarkdown(const nlohmann::json& doc);

/// The suite's failure table (SuiteMarkdown) for a suite JSON, RunMarkdown otherwise, into
/// `file`.
bool WriteMarkdown(const nlohmann::json& doc, const std::string& file, std::string& error);

} // namespace tv

#endif
