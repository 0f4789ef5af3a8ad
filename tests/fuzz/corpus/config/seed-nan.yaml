trial: {duration_s: .nan}
