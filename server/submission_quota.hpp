#pragma once
// How much queued work the service takes (issue 14, item 2): at most max_queue items queued or
// running in all (the store's work_queue), and at most max_per_submitter of them from one submitter,
// so that one client cannot fill the queue for everyone. A submitter is the client's address (one
// token is shared by every client, so it names no one); behind a reverse proxy every request comes
// from the proxy's address and the per-submitter limit acts as a second server limit
// (docs/http-api.md says how to limit clients there).
//
// A submitter's items are known from their submissions to this process: work a killed server left
// queued resumes on the next start and counts toward max_queue, but toward no submitter. Not
// thread-safe: the API calls it under its submission lock, between check and queueing.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "run_store.hpp"

namespace hvi::server {

struct QueueLimits {
  int max_queue = 100;  // items queued or running
  int max_per_submitter = 20;
};

class SubmissionQuota {
 public:
  SubmissionQuota(RunStore& store, QueueLimits limits) : store_(store), limits_(limits) {}

  // Throws ApiError 429 (field "queue") when the queue, or the submitter's share of it, is full;
  // checked before the submission is looked up, so a repeat of queued work is refused too then.
  void check(const std::string& submitter);
  // The submitter's submission left this campaign or run request in `state`: it counts for them
  // while it is queued or running.
  void record(const std::string& submitter, WorkKind kind, std::int64_t id, CampaignState state);

  const QueueLimits& limits() const { return limits_; }

 private:
  bool outstanding(WorkKind kind, std::int64_t id);  // queued or running, in the store
  int outstanding_of(const std::string& submitter);  // forgets what has ended

  RunStore& store_;
  QueueLimits limits_;
  std::map<std::string, std::set<std::pair<WorkKind, std::int64_t>>> items_;
};

}  // namespace hvi::server
