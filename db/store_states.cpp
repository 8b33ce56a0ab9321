#include "store_states.hpp"

#include <array>
#include <utility>

#include "sqlite.hpp"  // StoreError

namespace hvi {
namespace {

constexpr std::array<std::pair<CampaignState, std::string_view>, 5> campaign_state_names = {{
    {CampaignState::queued, "queued"},
    {CampaignState::running, "running"},
    {CampaignState::done, "done"},
    {CampaignState::cancelled, "cancelled"},
    {CampaignState::error, "error"},
}};
constexpr std::array<std::pair<WorkState, std::string_view>, 4> work_state_names = {{
    {WorkState::queued, "queued"},
    {WorkState::running, "running"},
    {WorkState::done, "done"},
    {WorkState::cancelled, "cancelled"},
}};
constexpr std::array<std::pair<WorkKind, std::string_view>, 2> work_kind_names = {{
    {WorkKind::campaign, "campaign"},
    {WorkKind::run, "run"},
}};
constexpr std::array<std::pair<BracketEnd, std::string_view>, 2> bracket_end_names = {{
    {BracketEnd::no_fail, "no_fail"},
    {BracketEnd::fail, "fail"},
}};

template <typename Enum, std::size_t N>
std::string name_of(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
  for (const auto& [e, name] : names)
    if (e == value) return std::string(name);
  throw StoreError("unnamed enum value " + std::to_string(static_cast<int>(value)));
}

template <typename Enum, std::size_t N>
Enum parse_name(const std::array<std::pair<Enum, std::string_view>, N>& names, std::string_view text,
                std::string_view what) {
  for (const auto& [e, name] : names)
    if (name == text) return e;
  throw StoreError("unknown " + std::string(what) + " '" + std::string(text) + "'");
}

}  // namespace

std::string to_string(CampaignState state) { return name_of(campaign_state_names, state); }
std::string to_string(WorkState state) { return name_of(work_state_names, state); }
std::string to_string(WorkKind kind) { return name_of(work_kind_names, kind); }
std::string to_string(BracketEnd end) { return name_of(bracket_end_names, end); }
CampaignState parse_campaign_state(std::string_view text) {
  return parse_name(campaign_state_names, text, "campaign state");
}
WorkState parse_work_state(std::string_view text) { return parse_name(work_state_names, text, "work state"); }
WorkKind parse_work_kind(std::string_view text) { return parse_name(work_kind_names, text, "work kind"); }
BracketEnd parse_bracket_end(std::string_view text) { return parse_name(bracket_end_names, text, "bracket end"); }

}  // namespace hvi
