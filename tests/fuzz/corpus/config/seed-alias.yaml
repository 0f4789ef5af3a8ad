trial:
  seed: &a 1
  duration_s: *a
