#pragma once
// The states a campaign, a run request and a work item can be in, and the ends of a bracket, as the
// store spells them.
#include <string>
#include <string_view>

namespace hvi {

// A campaign's, one of its velocities' or a run request's state.
enum class CampaignState { queued, running, done, cancelled, error };
// A queue item's state; kind says what ref_id names.
enum class WorkState { queued, running, done, cancelled };
enum class WorkKind { campaign, run };
// Which end of a campaign velocity's bracket [d_no_fail, d_fail] a mesh-check run reruns.
enum class BracketEnd { no_fail, fail };

std::string to_string(CampaignState state);
std::string to_string(WorkState state);
std::string to_string(WorkKind kind);
std::string to_string(BracketEnd end);
// Throw StoreError naming the text when it is not one of the states/kinds above.
CampaignState parse_campaign_state(std::string_view text);
WorkState parse_work_state(std::string_view text);
WorkKind parse_work_kind(std::string_view text);
BracketEnd parse_bracket_end(std::string_view text);

}  // namespace hvi
