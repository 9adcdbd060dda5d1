#include "actors/actor_node.h"

#include <chrono>
#include <csignal>
#include <cstdio>

#include "core/dds/node_status_msg.h"
#include "core/dds/roles.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {
namespace {

using SteadyTime = std::chrono::steady_clock;

// the slice of env steps between two polls of DDS: short enough that new weights, requests
// and Stop() are seen within a few milliseconds
constexpr int kStepSlice = 256;

}  // namespace

ActorNode::~ActorNode() = default;

StatusOr<std::unique_ptr<ActorNode>> ActorNode::Create(const ActorNodeOptions& o) {
  if (o.envs < 1 || o.envs > 256) {
    return InvalidArgument("actor envs must be 1..256, not " + std::to_string(o.envs));
  }
  std::unique_ptr<ActorNode> node(new ActorNode(o));
  CLRVIS_ASSIGN_OR_RETURN(node->worker_, RolloutWorker::Create(o.rollout));
  CLRVIS_ASSIGN_OR_RETURN(node->sampler_, StateSampler::Create(o.rollout.env, o.rollout.model_file,
                                                               o.render, o.rollout.actor_id));
  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  auto* p = node->participant_.get();
  node->peers_ = dds::WatchPeersOf(p, "actor", o.dds.discovery_deadline_s, &node->clock_);
  CLRVIS_ASSIGN_OR_RETURN(node->weights_, dds::Reader<msg::PolicyWeights>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->requests_, dds::Reader<msg::SampleRequest>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->chunks_, dds::Writer<msg::RolloutChunk>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, dds::Writer<msg::LabelFrame>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->status_, dds::Writer<msg::NodeStatus>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->statuses_, dds::Reader<msg::NodeStatus>::Create(p));
  ActorNode* self = node.get();
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::PolicyWeights>(
      node->weights_.get(), [self](const msg::PolicyWeights& w) { self->OnWeights(w); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::SampleRequest>(
      node->requests_.get(), [self](const msg::SampleRequest& r) { self->OnRequest(r); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::NodeStatus>(
      node->statuses_.get(), [self](const msg::NodeStatus& s) { self->OnStatus(s); }));
  return node;
}

void ActorNode::OnWeights(const msg::PolicyWeights& weights) {
  if (weights.version() <= version_) {
    ++counters_.stale_weights;
    return;
  }
  auto snapshot = FromMessage(weights);
  const Env& env = sampler_->env();
  const RolloutOrder rollout = RolloutOf(weights);
  bool plausible = rollout.work.size() <= 65536;
  for (const SlotWork& w : rollout.work) plausible = plausible && w.steps <= (1u << 24);
  if (!snapshot.ok() || snapshot->env != options_.rollout.env ||
      snapshot->obs_dim != env.obs_dim() || snapshot->act_dim != env.act_dim() || !plausible) {
    ++counters_.malformed_weights;
    return;
  }
  if (Status s = worker_->SetWork(weights.version(), rollout.seed, rollout.work); !s.ok()) {
    ++counters_.malformed_weights;  // a slot state that does not fit the environment
    std::fprintf(stderr, "%s: refused the weights' rollout: %s\n",
                 options_.rollout.actor_id.c_str(), s.ToString().c_str());
    return;
  }
  policy_ = std::make_unique<SnapshotPolicy>(std::move(*snapshot));
  version_ = weights.version();
}

void ActorNode::OnRequest(const msg::SampleRequest& request) {
  const StateSampler::Offered offered = sampler_->Offer(FromMessage(request));
  if (offered == StateSampler::Offered::kNotOurs || offered == StateSampler::Offered::kInvalid) {
    ++counters_.ignored_requests;
  }
}

void ActorNode::OnStatus(const msg::NodeStatus& s) {
  if (s.role() != "learner") return;
  if (s.health() == msg::Health::HEALTH_STOPPING) {
    learner_finished_ = true;
    loop_.Stop();
    return;
  }
  const NodeReport learner = FromMessage(s);
  suspect_ = learner.Counter(kSuspectCounterPrefix + options_.rollout.actor_id).has_value();
  if (suspect_) ++suspected_;
}

void ActorNode::SayWhyWaiting(const SampleRequest& request, int matched) {
  const auto now = std::chrono::steady_clock::now();
  if (!waiting_since_) waiting_since_ = now;
  if (now - *waiting_since_ < std::chrono::seconds(10) ||
      (last_said_ && now - *last_said_ < std::chrono::seconds(10))) {
    return;
  }
  last_said_ = now;
  std::string roles;
  for (const std::string& r : frames_->ReaderRoles())
    roles += (roles.empty() ? "" : ", ") + (r.empty() ? "?" : r);
  std::fprintf(stderr,
               "%s: round %u's states wait for policy %llu (have %llu) and readers of %u of the "
               "run's frame-reading roles (%d matched; readers: %s; %d matched in all)\n",
               options_.rollout.actor_id.c_str(), request.round,
               static_cast<unsigned long long>(request.policy_version),
               static_cast<unsigned long long>(version_), request.frame_readers, matched,
               roles.empty() ? "none" : roles.c_str(), frames_->Matched());
}

StatusOr<bool> ActorNode::Work() {
  if (!policy_ || options_.fault == ActorNodeOptions::Fault::kNeverDeliver) return false;
  if (worker_->has_work() && chunks_->Matched() > 0) {  // a learner to send to
    CLRVIS_ASSIGN_OR_RETURN(int steps,
                            worker_->Step(policy_.get(), kStepSlice, [this](const RolloutChunk& c) {
                              return chunks_->Write(ToMessage(c));
                            }));
    if (steps > 0) return true;
  }
  const SampleRequest* request = sampler_->current();
  if (request == nullptr) return false;
  // the run's roles that read frames (learner, embedder, labeler), each matched at least once;
  // frame_readers beyond them asks for a recorder of the run as well (tests/data/make_captures.sh,
  // bench/record_rounds.sh: a capture that misses no frame of any round)
  static const std::vector<std::string> kReaders =
      dds::NodeReadersOf(dds::TopicTraits<msg::LabelFrame>::kName);
  int matched = frames_->RolesMatched(kReaders);
  if (request->frame_readers > kReaders.size()) matched += frames_->RolesMatched({"recorder"});
  if (version_ < request->policy_version || matched < static_cast<int>(request->frame_readers)) {
    SayWhyWaiting(*request, matched);
    return false;
  }
  waiting_since_.reset();
  CLRVIS_ASSIGN_OR_RETURN(bool sampled,
                          sampler_->SampleEpisode(policy_.get(), [this](const LabelFrame& f) {
                            return frames_->Write(ToMessage(f));
                          }));
  if (sampled && options_.fault == ActorNodeOptions::Fault::kDieMidSample) {
    std::fprintf(stderr, "%s: fault die-mid-sample: killing itself after %llu frames\n",
                 options_.rollout.actor_id.c_str(),
                 static_cast<unsigned long long>(sampler_->frames()));
    std::raise(SIGKILL);
  }
  return sampled;
}

NodeReport ActorNode::Report() const {
  NodeReport r;
  r.role = "actor";
  r.node_id = options_.rollout.actor_id;
  r.round = sampler_->last_round() < 0 ? 0 : static_cast<uint32_t>(sampler_->last_round());
  r.health = Health::kOk;
  if (options_.fault == ActorNodeOptions::Fault::kNeverDeliver) {
    r.detail = "fault never-deliver: takes its slots, sends nothing of them";
  }
  if (suspect_) {
    r.health = Health::kDegraded;
    r.detail =
        "the learner holds this actor suspect: it held work past its progress deadline, "
        "which went to another actor" +
        (r.detail.empty() ? "" : "; " + r.detail);
  }
  dds::AddPeerWaiting(*peers_, &r);
  r.Add("suspected", suspected_);
  r.Add("envs", static_cast<uint64_t>(options_.envs));
  r.Add("steps", worker_->steps());
  r.Add("chunks", worker_->chunks());
  r.Add("frames", sampler_->frames());
  r.Add("stale_weights", counters_.stale_weights);
  r.Add("malformed_weights", counters_.malformed_weights);
  r.Add("ignored_requests", counters_.ignored_requests);
  r.Add("foreign_samples", participant_->foreign_samples());
  r.Add("policy_version", version_);
  r.Add("learner_finished", learner_finished_ ? 1 : 0);
  return r;
}

void ActorNode::PublishStatus() {
  (void)status_->Write(ToMessage(Report()));  // best effort: the next one follows in a second
  last_status_ = SteadyTime::now();
}

Status ActorNode::Run(const std::atomic<bool>* stop_flag) {
  while (!loop_.stopped() && !(stop_flag != nullptr && stop_flag->load())) {
    CLRVIS_RETURN_IF_ERROR(peers_->Check());
    if (SteadyTime::now() - last_status_ >= std::chrono::seconds(1)) PublishStatus();
    CLRVIS_ASSIGN_OR_RETURN(bool worked, Work());
    if (worked) {
      loop_.Poll();
    } else {
      CLRVIS_RETURN_IF_ERROR(loop_.WaitAndPoll(std::chrono::milliseconds(200)).status());
    }
  }
  return Status::Ok();
}

}  // namespace clrvis
