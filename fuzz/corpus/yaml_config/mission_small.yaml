# A small, quick episode for the CLI contract tests.
world:
  size_m: 150
mission:
  sim_time_limit_s: 60
sim:
  spawn:
    min_distance_to_target_m: 20
    max_distance_to_target_m: 35
