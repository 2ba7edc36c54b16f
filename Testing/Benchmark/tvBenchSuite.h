// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvBenchSuite.h
 * @brief The suites of tetra-bench (`--suite stability`: where each method fails;
 *        `--suite features`: every method on the feature variants), as data (the suite JSON)
 *        and as a table (Markdown).
 *
 * The suite JSON is a tetra-bench document (docs/design.md section 6: "machine", "scenes" with one
 * result per method, so ../shared/tools/check_bench.py reads it) with two more sections:
 *  - "sorts": per adversarial scene and sort (mpvo, mpvonc, xmpvo, vtk-cell-center; rows as
 *    tetra-bench --sort writes them, tvSortBench.h) on the tets the mappers render: the order
 *    of pose 1 checked pair by pair (violations: overlapping pairs in the wrong order plus
 *    cells missing or repeated; null above --check-limit tets) and cycles_found (the most
 *    over poses 1..frames), each scene's sorts in a child process (status as for methods);
 *  - "suite": its parameters (size, frames, timeout_s, check_limit, rmse_limit, methods,
 *    command).
 * A result of a sort-based method also gets "sort_key" (which of the four sorts its mapper
 * used, from its "sort" note), "sort_violations" and "sort_cycles_found" from "sorts".
 */
#ifndef tvBenchSuite_h
#define tvBenchSuite_h

#include "tvJson.h"

#include <string>

namespace tv
{

/// A result with rmse above this is "inaccurate" in the failure table of `suite`
/// (stability: 0.01; features: 1/255).
double SuiteRmseLimit(const std::string& suite = "stability");

/// Copy the "sorts" figures into the results of the sort-based methods (see above).
void AnnotateSortFigures(nlohmann::json& doc);

/**
 * The failure table: methods as columns, scenes as rows, each cell "ok" and its rmse, or
 * the failure; then one line per failure saying why (status and reason, rmse above the
 * limit, NaN pixels); then the sorts' table. Works on any tetra-bench JSON.
 */
std::string SuiteMarkdown(const nlohmann::json& doc);

/// (tvBenchRunTable.h's WriteMarkdown writes it to a file.)

} // namespace tv

#endif
