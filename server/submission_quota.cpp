#include "submission_quota.hpp"

#include "api_error.hpp"

namespace hvi::server {
namespace {

bool active(CampaignState state) { return state == CampaignState::queued || state == CampaignState::running; }

}  // namespace

bool SubmissionQuota::outstanding(WorkKind kind, std::int64_t id) {
  if (kind == WorkKind::campaign) {
    const std::optional<Campaign> campaign = store_.get_campaign(id);
    return campaign && active(campaign->state);
  }
  const std::optional<RunRequest> request = store_.get_run_request(id);
  return request && active(request->state);
}

int SubmissionQuota::outstanding_of(const std::string& submitter) {
  const auto found = items_.find(submitter);
  if (found == items_.end()) return 0;
  auto& items = found->second;
  for (auto it = items.begin(); it != items.end();)
    it = outstanding(it->first, it->second) ? std::next(it) : items.erase(it);
  const int n = static_cast<int>(items.size());
  if (n == 0) items_.erase(found);
  return n;
}

void SubmissionQuota::check(const std::string& submitter) {
  const QueueCounts counts = store_.queue_counts();
  const int queued = counts.queued + counts.running;
  if (queued >= limits_.max_queue)
    throw ApiError(429, "queue",
                   "the server's queue is full: " + std::to_string(queued) +
                       " items queued or running, its limit (hvi " + "serve --max-queue " +
                       std::to_string(limits_.max_queue) + "); submit again when some have ended");
  const int mine = outstanding_of(submitter);
  if (mine >= limits_.max_per_submitter)
    throw ApiError(429, "queue",
                   "this submitter (" + submitter + ") has " + std::to_string(mine) +
                       " items queued or running, the most one submitter may have (hvi serve " +
                       "--max-queue-per-submitter " + std::to_string(limits_.max_per_submitter) +
                       "); submit again when some have ended");
}

void SubmissionQuota::record(const std::string& submitter, WorkKind kind, std::int64_t id, CampaignState state) {
  if (active(state)) items_[submitter].insert({kind, id});
}

}  // namespace hvi::server
