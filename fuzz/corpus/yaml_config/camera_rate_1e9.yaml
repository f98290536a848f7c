sim:
  camera:
    rate_hz: 1e9
