#include "core/dds/feedback_msg.h"

namespace clrvis {

msg::ClusterRanking ToMessage(const ClusterRanking& r) {
  msg::ClusterRanking m;
  m.round(r.round);
  m.labeler_id(r.labeler_id);
  m.labeler_kind(r.labeler_kind);
  m.human_seconds(r.human_seconds);
  for (const auto& c : r.clusters) {
    msg::RankedCluster cluster;
    cluster.state_ids(c);
    m.clusters().push_back(cluster);
  }
  return m;
}

ClusterRanking FromMessage(const msg::ClusterRanking& m) {
  ClusterRanking r;
  r.round = m.round();
  r.labeler_id = m.labeler_id();
  r.labeler_kind = m.labeler_kind();
  r.human_seconds = m.human_seconds();
  for (const auto& c : m.clusters()) r.clusters.push_back(c.state_ids());
  return r;
}

msg::Comparisons ToMessage(const ComparisonSet& s) {
  msg::Comparisons m;
  m.round(s.round);
  m.labeler_id(s.labeler_id);
  m.human_seconds(s.human_seconds);
  for (const auto& p : s.pairs) {
    msg::Comparison c;
    c.first(p.first);
    c.second(p.second);
    c.preference(p.preference);
    m.pairs().push_back(c);
  }
  return m;
}

ComparisonSet FromMessage(const msg::Comparisons& m) {
  ComparisonSet s;
  s.round = m.round();
  s.labeler_id = m.labeler_id();
  s.human_seconds = m.human_seconds();
  for (const auto& p : m.pairs()) s.pairs.push_back({p.first(), p.second(), p.preference()});
  return s;
}

}  // namespace clrvis
