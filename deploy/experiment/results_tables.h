// The tables of results/README.md, made from the experiments' CSVs (`clrvis tables`), so no
// number in a sentence can drift from its data. The paper's claims, each with its verdict by a
// fixed rule (claims_table.h), the builds that made the folders (each folder's report.md: the
// commit and flavour of its jobs, ParseReportProvenance), the human-time model's seconds of a
// ranking and of a comparison (human_time_tables.h), then from each experiment folder's
// results.csv (and break_even.csv where there is one):
//   - H1: CLRVis against DRLHP at equal human time (the folders that ran both: short-term,
//     ablation, noise), with the paired interval and test, Welch's test and Cohen's d;
//   - the speed-up in human time to DRLHP's best mean return (to CLRVis's best where CLRVis
//     never reaches DRLHP's), every folder with a DRLHP variant, with its interval over seeds
//     (speed_up_interval.h);
//   - H2 from the long-term folders: each DRLHP budget's final return against CLRVis's, paired
//     (long_term_tables.h);
//   - the reward models' agreement with the oracle, all pairs and the top quarter, full CLRVis
//     and each DRLHP (agreement_tables.h);
//   - the ablations and the noise sweep (method_comparison.h);
//   - the break-even sweeps (break_even_tables.h): the break-even seconds of a ranking per M,
//     DRLHP's final return at each budget, and the M the rule of docs/experiment.md chooses;
//   - from maps.csv where there is one (experiment_maps.h): the t-SNE progression (a folder
//     whose one CLRVis method is full CLRVis: its maps' states' mean oracle reward and gap
//     ratio at rounds 0, 4, 8 and the last, each seed's change from its round 0 paired) and
//     the maps of CLRVis's variants (each ablation or noise level against full CLRVis at its
//     last round, paired);
//   - every variant's mean return round by round (folders with ablations or noise levels);
//   - whether full CLRVis has stopped improving (each seed's last round against the round a
//     quarter of its rounds before, paired);
//   - the machine time, from jobs.csv where there is one: the jobs, their seconds in all and
//     the median of each kind (CLRVis, DRLHP, oracle);
//   - every method's final return.
// The README holds them between two markers; the first names the folders, relative to the
// README:
//   <!-- clrvis tables: reacher half_cheetah reacher-long -->
//   ... (generated)
//   <!-- /clrvis tables -->
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_data.h"
#include "deploy/experiment/human_time_tables.h"

namespace clrvis::cli {

// The Markdown tables of these experiments (and, first, of the human-time model's folders).
std::string ResultsTables(const std::vector<ExperimentData>& experiments,
                          const std::vector<HumanTimeData>& human_time = {});

// The folders the README's first marker names; the README with the text between its markers
// replaced by `tables`. An error when the markers are missing, repeated or out of order.
StatusOr<std::vector<std::string>> TablesFolders(const std::string& readme);
StatusOr<std::string> ReplaceTablesBlock(const std::string& readme, const std::string& tables);
// where the generated text lies: [first, second), between the markers
StatusOr<std::pair<size_t, size_t>> TablesBlockSpan(const std::string& readme);

}  // namespace clrvis::cli
