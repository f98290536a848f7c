sim:
  lidar:
    rate_hz: 1e9
