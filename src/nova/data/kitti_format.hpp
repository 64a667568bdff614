#pragma once
// KITTI tracking layout as a DatasetFormat (see kitti_dataset.hpp for the folder layout).
// Results go to OUT/<seq>.txt in KITTI tracking result format, camera frame, with the matched
// detection's own 2D box where it has one (as AB3DMOT writes it), else the projected 3D box.
// open() and result_sink() stream: one sequence (and one frame) in memory at a time.
#include <memory>

#include "nova/data/dataset_format.hpp"
#include "nova/data/kitti_dataset.hpp"

namespace nova {

std::unique_ptr<DatasetFormat> make_kitti_format();

// Converts one sequence's results to KITTI rows using that sequence's calibration.
std::vector<KittiResultRow> to_kitti_rows(const SequenceResult& result, const KittiCalib& calib);
// The rows of one frame (index `frame`), appended to `rows`; to_kitti_rows frame by frame.
void append_kitti_rows(int frame, const std::vector<TrackedObject>& objects, const KittiCalib& calib,
                       std::vector<KittiResultRow>& rows);

}  // namespace nova
