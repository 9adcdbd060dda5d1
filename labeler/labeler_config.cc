#include "labeler/labeler_config.h"

#include "core/yaml_fields.h"

namespace clrvis {

const char* LabelerKindName(LabelerKind kind) {
  switch (kind) {
    case LabelerKind::kSimulated:
      return "simulated";
    case LabelerKind::kDrlhp:
      return "drlhp";
    case LabelerKind::kHuman:
      return "human";
  }
  return "?";
}

Status DrlhpLabelerConfig::Validate(const std::string& file) const {
  if (!(seconds_per_comparison > 0)) {
    return FieldError(file, "labeler.drlhp.seconds_per_comparison", "seconds > 0");
  }
  if (mode == DrlhpMode::kEqualTime && !(clrvis_seconds_per_round >= seconds_per_comparison)) {
    return FieldError(file, "labeler.drlhp.clrvis_seconds_per_round",
                      "at least one comparison's seconds");
  }
  if (mode == DrlhpMode::kSchedule) {
    // the learner waits for feedback every round, so a round without comparisons would stall
    // the run: refused here instead
    auto counts = DrlhpSchedule(schedule);
    if (!counts.ok()) return FieldError(file, "labeler.drlhp.schedule", counts.status().message());
    for (size_t k = 0; k < counts->size(); ++k) {
      if ((*counts)[k] < 1) {
        return FieldError(file, "labeler.drlhp.schedule.total",
                          "enough comparisons for every round: " + std::to_string(schedule.total) +
                              " give round " + std::to_string(k) + " none");
      }
    }
  }
  if (candidates < 1 || candidates > kMaxCandidatesPerQuery) {
    return FieldError(file, "labeler.drlhp.candidates",
                      "pairs drawn per query, 1.." + std::to_string(kMaxCandidatesPerQuery));
  }
  return teacher.Validate(file);
}

Status HumanLabelerConfig::Validate(const std::string& file) const {
  if (port < 0 || port > 65535) return FieldError(file, "labeler.human.port", "0..65535");
  if (host.empty()) return FieldError(file, "labeler.human.host", "an address to bind");
  if (!token.empty() && token.size() < 32) {
    return FieldError(file, "labeler.human.token",
                      "at least 32 characters (or none: a random one each session)");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, HumanLabelerConfig* out) {
  f->Read("task", &out->task, {{"rank", HumanTask::kRank}, {"compare", HumanTask::kCompare}});
  f->Read("host", &out->host);
  f->Read("allow_remote", &out->allow_remote);
  f->Read("port", &out->port);
  f->Read("token", &out->token);
  f->Read("log_file", &out->log_file);
}

Status LabelerConfig::Validate(const std::string& file) const {
  CLRVIS_RETURN_IF_ERROR(human.Validate(file));
  CLRVIS_RETURN_IF_ERROR(simulated_human.Validate(file));
  CLRVIS_RETURN_IF_ERROR(drlhp.Validate(file));
  if (!(frame_timeout_s > 0)) return FieldError(file, "labeler.frame_timeout_s", "seconds > 0");
  return Status::Ok();
}

// (in clrvis, not an unnamed namespace: ReadSection finds them by argument-dependent lookup)
void ReadFields(YamlFields* f, TeacherConfig* out) {
  f->Read("mistake_probability", &out->mistake_probability);
  f->Read("beta", &out->beta);
  f->Read("equal_threshold", &out->equal_threshold);
}
void ReadFields(YamlFields* f, DrlhpScheduleConfig* out) {
  f->Read("total", &out->total);
  f->Read("initial_fraction", &out->initial_fraction);
  f->Read("rounds", &out->rounds);
  f->Read("steps_per_round", &out->steps_per_round);
}
void ReadFields(YamlFields* f, DrlhpLabelerConfig* out) {
  f->Read("seconds_per_comparison", &out->seconds_per_comparison);
  f->Read("mode", &out->mode,
          {{"equal_time", DrlhpMode::kEqualTime}, {"schedule", DrlhpMode::kSchedule}});
  f->Read("clrvis_seconds_per_round", &out->clrvis_seconds_per_round);
  ReadSection(f, "schedule", &out->schedule);
  ReadSection(f, "teacher", &out->teacher);
  f->Read("query_selection", &out->query_selection,
          {{"uniform", QuerySelection::kUniform}, {"disagreement", QuerySelection::kDisagreement}});
  f->Read("candidates", &out->candidates);
}

void ReadFields(YamlFields* f, LabelerConfig* out) {
  f->Read("kind", &out->kind,
          {{"simulated", LabelerKind::kSimulated},
           {"drlhp", LabelerKind::kDrlhp},
           {"human", LabelerKind::kHuman}});
  ReadSection(f, "simulated_human", &out->simulated_human);
  ReadSection(f, "drlhp", &out->drlhp);
  ReadSection(f, "human", &out->human);
  f->Read("frame_timeout_s", &out->frame_timeout_s);
}

}  // namespace clrvis
