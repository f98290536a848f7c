# A flight ceiling no validator bounded: the ray caster asserted (exit 134).
world:
  max_altitude_m: 1e20
