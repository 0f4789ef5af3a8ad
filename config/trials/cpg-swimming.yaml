# Swimming: the cpg network at drive 4 (swimming range (3, 5]). Limb oscillators off, limbs folded
# back by the retractors (fold_retractor 0.6); the body oscillators at nu = 0.2 * 4 + 0.3 = 1.1 Hz,
# R = 0.065 * 4 + 0.196 = 0.456, a travelling wave from head to tail (2 pi / 14 per joint).
trial:
  environment: water       # ground | water
  duration_s: 10.0         # simulated time, s
  seed: 1                  # draws the initial oscillator phases (uniform in [0, 2 pi))
controller:
  plugin: cpg
  cpg:
    drive_left: 4.0        # descending drive to the left oscillators
    drive_right: 4.0       # descending drive to the right oscillators
