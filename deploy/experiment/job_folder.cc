#include "deploy/experiment/job_folder.h"

#include <nlohmann/json.hpp>

#include "core/files.h"

namespace clrvis::cli {

JobBuild JobBuild::Of(const BuildInfo& build) {
  return {build.commit, build.Flavour(), build.binary};
}

bool JobBuild::SameResultsAs(const JobBuild& other) const {
  const bool dirty = commit.find("-dirty") != std::string::npos;
  return commit == other.commit && flavour == other.flavour && (!dirty || binary == other.binary);
}

std::string JobBuild::Describe() const { return "commit " + commit + " (binary " + binary + ")"; }

std::string JobBuild::ResultsName() const {
  const bool dirty = commit.find("-dirty") != std::string::npos;
  return "commit " + commit + ", " + flavour + (dirty ? ", binary " + binary : "");
}

bool IsBuildName(const std::string& name) {
  return !name.empty() && name.size() <= 1000 && name.find_first_of("\n|") == std::string::npos;
}

StatusOr<std::optional<JobDone>> ReadDone(const JobSpec& job) {
  const std::string path = job.dir + "/DONE";
  if (!PathExists(path)) return std::optional<JobDone>();
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, 1 << 16));
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("seconds") || !j["seconds"].is_number() ||
      !j.contains("build") || !j["build"].is_object()) {
    return DataLoss("'" + path + "' is not a job's DONE of this version (seconds, host, build): " +
                    "delete " + job.dir + " to run the job again");
  }
  JobDone d;
  d.seconds = j["seconds"].get<double>();
  d.host = j.value("host", "");
  const nlohmann::json& b = j["build"];
  d.build = {b.value("commit", ""), b.value("flavour", ""), b.value("binary", "")};
  return std::optional<JobDone>(d);
}

Status MarkDone(const JobSpec& job, const JobDone& done) {
  const nlohmann::json j = {{"seconds", done.seconds},
                            {"host", done.host},
                            {"build",
                             {{"commit", done.build.commit},
                              {"flavour", done.build.flavour},
                              {"binary", done.build.binary}}}};
  return ReplaceFile(job.dir + "/DONE", j.dump(1) + "\n");
}

Status CheckJobComplete(const JobSpec& job) {
  const std::string metrics =
      job.run_dir() + (job.method.takes_feedback() ? "/metrics.csv" : "/curve.csv");
  if (!PathExists(metrics)) {
    return DataLoss("the finished job " + job.name + " has no " + metrics +
                    " (a half-copied job folder?): delete " + job.dir + " to run it again");
  }
  return Status::Ok();
}

StatusOr<std::unique_ptr<FolderLock>> LockJob(const JobSpec& job) {
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(job.dir));
  auto lock = FolderLock::Acquire(job.dir);
  if (!lock.ok() && lock.status().code() == StatusCode::kFailedPrecondition) {
    return FailedPrecondition("job " + job.name +
                              " is being run already: " + lock.status().message());
  }
  return lock;
}

}  // namespace clrvis::cli
