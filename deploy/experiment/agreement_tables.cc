#include "deploy/experiment/agreement_tables.h"

#include <cmath>
#include <map>
#include <sstream>

namespace clrvis::cli {
namespace {

// CLRVis as the paper's (at any M: the break-even sweep's) or a DRLHP
bool ClrvisAtAnyMOrDrlhp(const ExperimentMethod& m) {
  return m == ExperimentMethod::Clrvis(m.ranked_clusters) ||
         m.kind == ExperimentMethod::Kind::kDrlhp;
}

// a's top quarter against b's over the seeds both have, paired
PairedValues PairedTop(const Agreement& a, const Agreement& b) {
  PairedValues p;
  for (size_t i = 0; i < a.seeds.size(); ++i) {
    for (size_t j = 0; j < b.seeds.size(); ++j) {
      if (a.seeds[i] != b.seeds[j]) continue;
      p.at.push_back(a.top[i]);
      p.from.push_back(b.top[j]);
    }
  }
  return p;
}

}  // namespace

std::vector<Agreement> AgreementsOf(const ExperimentData& e) {
  struct Sum {
    double all = 0, top = 0;
    int rounds = 0;
  };
  std::map<ExperimentMethod, std::map<int, Sum>> sums;  // method -> seed -> its rounds' sums
  for (const Row& r : e.rows) {
    if (!ClrvisAtAnyMOrDrlhp(r.method) || !std::isfinite(r.heldout_agreement) ||
        !std::isfinite(r.heldout_agreement_top)) {
      continue;
    }
    Sum& s = sums[r.method][r.seed];
    s.all += r.heldout_agreement;
    s.top += r.heldout_agreement_top;
    ++s.rounds;
  }
  std::vector<Agreement> out;
  for (const auto& [method, by_seed] : sums) {
    Agreement a;
    a.method = method;
    for (const auto& [seed, s] : by_seed) {
      a.seeds.push_back(seed);
      a.all.push_back(s.all / s.rounds);
      a.top.push_back(s.top / s.rounds);
    }
    out.push_back(a);
  }
  return out;
}

std::string AgreementTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    const std::vector<Agreement> agreements = AgreementsOf(e);
    const Agreement* clrvis = nullptr;
    for (const Agreement& a : agreements) {
      if (a.method == ExperimentMethod::Clrvis()) clrvis = &a;
    }
    for (const Agreement& a : agreements) {
      // a method's runs linked into a later folder are shown once
      if (!FirstTime(&seen, RunsOf(e, [&a](const ExperimentMethod& m) { return m == a.method; }))) {
        continue;
      }
      std::string against = "-";
      if (clrvis != nullptr && &a != clrvis) {
        const PairedValues p = PairedTop(a, *clrvis);
        against = Interval(PairedChange(p), "%.3f");
      }
      r << "| " << e.name << " | " << a.method.Name() << " | " << a.seeds.size() << " | "
        << MeanSeCell(a.all, "%.3f") << " | " << MeanSeCell(a.top, "%.3f") << " | " << against
        << " |\n";
    }
  }
  const std::string rows = r.str();
  return rows.empty()
             ? ""
             : "\n### The reward models' agreement with the oracle\n\n"
               "The fraction of a round's state pairs each reward model orders as the oracle "
               "reward does, measured before it is refitted on the round (states it was not "
               "trained on; 0.5 is chance): each seed's mean over its rounds 1.., then mean ± "
               "s.e. over seeds, of all pairs and of the pairs in the top quarter by oracle "
               "reward. A method's runs already shown for an earlier folder are not repeated.\n\n"
               "| experiment | method | seeds | all pairs | top quarter | top quarter - "
               "CLRVis's, paired [95%] |\n|---|---|---|---|---|---|\n" +
                   rows;
}

}  // namespace clrvis::cli
