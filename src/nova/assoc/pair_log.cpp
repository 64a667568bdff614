#include "nova/assoc/pair_log.hpp"

#include <cstdio>

namespace nova {

const char* PairLog::header() {
  return "sequence,frame,track_id,detection,label,p_prior,p_refiner,vetoed,track_x,track_y,det_x,det_y,question,rescued\n";
}

RefinedCellObserver PairLog::observer() {
  return [this](const RefinedCell& cell) {
    char row[256];
    std::snprintf(row, sizeof row, ",%d,%d,%d,%s,%.6f,%.6f,%d,%.3f,%.3f,%.3f,%.3f,%s,%d\n", cell.frame, cell.track.id,
                  cell.column, cell.detection.label.c_str(), cell.p_prior, cell.p_refiner, cell.vetoed ? 1 : 0,
                  cell.track.predicted.x, cell.track.predicted.y, cell.detection.box.x, cell.detection.box.y,
                  cell.rescue_question ? "rescue" : "veto", cell.rescued ? 1 : 0);
    rows_ += sequence_;
    rows_ += row;
  };
}

}  // namespace nova
