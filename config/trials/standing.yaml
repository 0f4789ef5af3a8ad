# Standing: every muscle of a kind held at one constant activation (tonic plugin, defaults):
# the limb pairs co-contract at 0.2 (stiff joints holding the rest posture under the body's
# weight), axial and protractor/retractor muscles off. Nothing tuned.
trial:
  environment: ground
  duration_s: 5.0
  seed: 1
controller:
  plugin: tonic
  tonic:
    axial: 0.0
    protractor: 0.0
    retractor: 0.0
    abductor: 0.2
    adductor: 0.2
    extensor: 0.2
    flexor: 0.2
