# Swimming: the cpg network at drive 4 (swimming range (3, 5]). Limb oscillators off, limbs folded
# back by the retractors; the body oscillators at nu = 0.2 * 4 + 0.3 = 1.1 Hz, R = 0.065 * 4 +
# 0.196 = 0.456, a travelling wave from head to tail (2 pi / 14 per joint).
# Tuned (cpg parameters only; measured seeds 1, 2, 3, 10 s: status ok, upright, forward,
# 0.45-0.46 BL/s, heading -3.7, +3.0, +1.7 deg; docs/cpg.md "Swimming with the body"):
#  - gain_axial 0.0055 (neck, trunk) and gain_tail 0.22: peaks 2 R g = 0.005 and 0.2, the
#    prescribed swimming's axial and tail amplitudes (the tail muscles are ~10x weaker, Table 2).
#    With one gain of 0.08 for all joints the body rolled over within a few seconds.
#  - limbs folded symmetrically: retractor 0.5, abductor = adductor = 0.2, knees 0.25.
trial:
  environment: water       # ground | water
  duration_s: 10.0         # simulated time, s
  seed: 1                  # draws the initial oscillator phases (uniform in [0, 2 pi))
controller:
  plugin: cpg
  cpg:
    drive_left: 4.0        # descending drive to the left oscillators
    drive_right: 4.0       # descending drive to the right oscillators
    gain_axial: 0.0055     # neck and trunk: peak 0.005 at d = 4
    gain_tail: 0.22        # tail: peak 0.2 at d = 4
    fold_retractor: 0.5    # folds the limbs back
    swim_abductor: 0.2     # folded limbs held symmetrically
    swim_adductor: 0.2
    extensor_tonic: 0.25
    flexor_tonic: 0.25
