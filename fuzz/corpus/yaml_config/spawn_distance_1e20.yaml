# A spawn band no validator bounded: the ray caster asserted (exit 134, issue 23).
sim:
  spawn:
    max_distance_to_target_m: 1e20
