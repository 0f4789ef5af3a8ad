# Transition: the drive ramps linearly from stepping (2) to swimming (4) between 2 s and 6 s.
# The limb oscillators switch off when the drive exceeds 3 (at t = 4 s); their amplitudes decay
# with time constant 2/a = 0.1 s (below 0.01 about 0.6 s later), and the body rhythm jumps from
# the limb frequency (0.6 Hz at d = 3) to the body frequency (0.9 Hz just above 3, 1.1 Hz at 4).
# Output gains as cpg-swimming.yaml (water); the stepping phase uses the cosine limb pattern.
trial:
  environment: water       # ground | water
  duration_s: 10.0         # simulated time, s
  seed: 1                  # draws the initial oscillator phases (uniform in [0, 2 pi))
controller:
  plugin: cpg
  cpg:
    drive_left: 2.0        # drive before the ramp (left oscillators)
    drive_right: 2.0       # drive before the ramp (right oscillators)
    drive_ramp_start_s: 2.0  # the ramp starts here, s
    drive_ramp_end_s: 6.0    # and ends here, s (both sides then hold drive_ramp_to)
    drive_ramp_to: 4.0       # drive reached at drive_ramp_end_s (swimming)
    gain_axial: 0.0055     # as cpg-swimming.yaml
    gain_tail: 0.22
    fold_retractor: 0.5
    swim_abductor: 0.2
    swim_adductor: 0.2
    extensor_tonic: 0.25
    flexor_tonic: 0.25
