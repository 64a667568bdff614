#pragma once
// A KITTI-layout dataset (kitti_dataset.hpp) one sequence at a time, for commands whose memory
// must not grow with the data (issue 14). Opening reads and checks every file once, a sequence
// at a time and a row at a time, so that bad input is reported before a command prints anything;
// it learns each sequence's frame count and whether its detection files are in frame order.
// read(i) then reads a sequence whole, as load_kitti_dataset does; frames(i) reads it a frame at
// a time — the detection files merged by frame, rows of one frame in the order Car, Pedestrian,
// Cyclist files, each file's in line order, which is the whole read's order — so that a
// 10^5-frame sequence is never held. A sequence whose files are not in frame order is read whole.
#include <memory>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/kitti_dataset.hpp"
#include "nova/data/sequence_source.hpp"

namespace nova {

std::unique_ptr<SequenceSource> open_kitti_sequences(const std::string& root, const ClassSplit& split,
                                                     const KittiLoadOptions& options);

}  // namespace nova
