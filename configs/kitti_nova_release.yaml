# KITTI tracking with the NOVA release's LM tracker (the faithful run): the LM alone decides
# association under the `tracker:` settings of configs/kitti.yaml — cost (1 − p_yes) + w·distance,
# no motion model, no gate — scored in fp32, each output row with the score of its own frame.
# Everything not stated here is configs/kitti.yaml's (`extends:`, data/preset.hpp).
extends: kitti.yaml

tracker:
  output_score: frame        # each row keeps the score reported at its frame (the release)

lm:
  model: models/nova-tiny-kitti  # the release's features (see train: below)
  bf16: false                # fp32, the reference precision
  kinematic_prior: ~         # no kinematic prior: the LM alone decides (`~` removes the key)

# The bundled model of the release's features (absolute geometry frame, 1 epoch; models/nova-tiny-kitti),
# not configs/kitti.yaml's track-extrapolated one: the faithful run keeps the release's input definition.
train:
  geometry_frame: absolute
  scratch: {epochs: 1}
