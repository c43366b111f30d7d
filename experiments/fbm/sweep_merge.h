#pragma once
// fbm sweep merge DIR -o table.csv [--pair-by AXIS [--reference VALUE] [--paired FILE]]
//
// Reads DIR/spec.json and every DIR/tasks-*-of-*.jsonl (a torn last line is ignored, a task
// written twice counts once) and writes, per cell (every axis but the seed), the number of
// seeds scored, missing and failed, and for each score its mean, median and 95 % interval: BCa
// bootstrap of the mean (lib/fbm/stats/confidence_intervals.h; 2 000 resamples, seeded by the
// score, so the table does not depend on how the sweep was run and equal cells get equal
// intervals) and for the share
// of exact recoveries Wilson's interval. With --pair-by, a second table compares each value of
// that axis with the reference value over the seeds both scored: the mean paired difference
// with its BCa interval, the median difference, Wilcoxon's signed-rank test and the p-value
// Holm-adjusted over the rows of the same score.

#include <CLI/CLI.hpp>

namespace fbm::cli {

// Registers `merge` under `sweep` and returns it.
CLI::App* AddSweepMergeCommand(CLI::App* sweep);

}  // namespace fbm::cli
