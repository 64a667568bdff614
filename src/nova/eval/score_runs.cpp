#include "nova/eval/score_runs.hpp"

#include <algorithm>
#include <functional>

#include "nova/core/error.hpp"

namespace nova {

namespace {
// Merged every few thousand scores, so that the buffer's size is fixed whatever the data's.
constexpr std::size_t kBatch = 4096;
}  // namespace

void DescendingScoreRuns::add(double score) {
  if (pending_.capacity() < kBatch) pending_.reserve(kBatch);
  if (pending_.size() == kBatch) merge();
  pending_.push_back(score);
}

void DescendingScoreRuns::add(const std::vector<double>& scores) {
  for (double s : scores) add(s);
}

void DescendingScoreRuns::merge() {
  if (pending_.empty()) return;
  ends_.clear();
  std::sort(pending_.begin(), pending_.end(), std::greater<double>());
  std::vector<std::pair<double, long>> merged;
  merged.reserve(runs_.size() + pending_.size());
  size_t a = 0, b = 0;
  auto push = [&](double v, long n) {
    if (!merged.empty() && merged.back().first == v) merged.back().second += n;
    else merged.emplace_back(v, n);
  };
  while (a < runs_.size() || b < pending_.size()) {
    if (b == pending_.size() || (a < runs_.size() && runs_[a].first >= pending_[b])) {
      push(runs_[a].first, runs_[a].second);
      ++a;
    } else {
      push(pending_[b++], 1);
    }
  }
  runs_ = std::move(merged);
  pending_.clear();
}

const std::vector<std::pair<double, long>>& DescendingScoreRuns::runs() {
  merge();
  return runs_;
}

long DescendingScoreRuns::count() {
  merge();
  if (ends_.empty() && !runs_.empty()) {
    long total = 0;
    for (const auto& r : runs_) ends_.push_back(total += r.second);
  }
  return ends_.empty() ? 0 : ends_.back();
}

double DescendingScoreRuns::at(long i) {
  NOVA_ASSERT(i >= 0 && i < count());
  const size_t run = static_cast<size_t>(std::upper_bound(ends_.begin(), ends_.end(), i) - ends_.begin());
  return runs_[run].first;
}

}  // namespace nova
