# A config from before issue 22: the trajectory optimiser's own speed limit is now the vehicle's
# (sim.drone.v_max_m_s); `airhunt run --config` must refuse it and name the replacement.
trajectory:
  optimizer:
    max_velocity_m_s: 3
