# Walking: the cpg network at drive 2 (stepping range 1-3). Limb oscillators at
# nu = 0.2 * 2 = 0.4 Hz, R = 0.131 * 2 + 0.131 = 0.393; the body oscillators are entrained by the
# limbs (standing-wave S, trunk and tail in antiphase). Other parameters: plugin defaults.
trial:
  environment: ground      # ground | water
  duration_s: 10.0         # simulated time, s
  seed: 1                  # draws the initial oscillator phases (uniform in [0, 2 pi))
controller:
  plugin: cpg
  cpg:
    drive_left: 2.0        # descending drive to the left oscillators (body left, lf, lh)
    drive_right: 2.0       # descending drive to the right oscillators (body right, rf, rh)
