#pragma once
// Scores kept as descending (score, count) runs instead of one entry each, for streamed
// evaluations whose recall sweep needs every TP score of the whole set: the protocols rank whole
// tracks by one (mean) score, so a set holds far fewer distinct scores than matches. Memory is
// one pair per distinct score plus a fixed buffer. Used by ClearMotStream (KITTI) and the
// nuScenes class stream.
#include <cstddef>
#include <utility>
#include <vector>

namespace nova {

class DescendingScoreRuns {
 public:
  void add(double score);
  void add(const std::vector<double>& scores);
  // The runs, highest score first; equal scores share one run.
  const std::vector<std::pair<double, long>>& runs();
  long count();  // scores added
  // The score of rank i (0 = highest) in the sorted list of every score added; i < count().
  double at(long i);

 private:
  void merge();
  std::vector<double> pending_;
  std::vector<std::pair<double, long>> runs_;
  std::vector<long> ends_;  // cumulative counts of runs_, built by at() after a merge
};

}  // namespace nova
