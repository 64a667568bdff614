# Sourced by the CLI tests that track shared KITTI sequences (not a test itself: tests/cli/*.sh
# are the tests). kitti_subset SHARED DIR: exits 77 (skip) when SHARED holds no KITTI tracking
# data, else links its calib/, detections/ and label_02/ into DIR and sets $kitti to the data's
# absolute path; the caller writes DIR/seqmap.txt with the sequences and frames it wants.
kitti_subset() {
  kitti="$1/kitti-tracking-train"
  [ -f "$kitti/seqmap.txt" ] || { echo "no KITTI data"; exit 77; }
  kitti=$(cd "$kitti" && pwd)
  mkdir -p "$2"
  for d in calib detections label_02; do ln -s "$kitti/$d" "$2/$d"; done
}
