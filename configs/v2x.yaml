# V2X-Seq-SPD vehicle-side preset (docs/design.md §1.1). Classes: the dataset's tracked classes
# (TrafficCone has no tracking annotation; Barrowlist is left outside both lists); the
# Base/Novel split is the NOVA paper's.
dataset: v2x
classes: [car, van, pedestrian, motorcyclist, bus, truck, cyclist, tricyclist, barrowlist]
aliases: {person_sitting: pedestrian}
base: [car, van, pedestrian, motorcyclist]
novel: [bus, truck, cyclist, tricyclist]

# Tracker loop (docs/design.md §1.5), the NOVA release's V2X-Seq-SPD settings. Keys: src/nova/track/tracker_config.hpp.
tracker:
  history: 3
  class_gate: false
  rule: yes_threshold
  yes_threshold: 0.5
  distance_weight: 0.1       # [1/m]
  detection_threshold: 0.1
  birth_threshold: 0.15
  gate: 4.0                  # [m] 3D centre distance
  min_hits: 1
  max_age: 3                 # [frames] removed once misses > 3 (the paper states 30)
  motion: none               # or constant_velocity (ours); the kinematic scorer always runs its CV (kinematic:)
  assignment: hungarian
  emit_lost: true
  lost_score: kept
  classes:
    truck: {gate: 8.0}
    bus: {gate: 8.0}
    pedestrian: {gate: 3.0}
    cyclist: {gate: 3.0}
    tricyclist: {gate: 3.0}
