# Sample simulator configuration. Each top-level key is one Options struct:
#   generator -> airhunt::world::GeneratorOptions   (airhunt world generate --config configs/world.yaml)
#   lidar     -> airhunt::sim::LidarOptions
#   camera    -> airhunt::sim::CameraOptions
#   drone     -> airhunt::sim::DroneOptions
#   spawn     -> airhunt::sim::SpawnOptions
# Values below are the defaults; the paper's (§VI-A) are marked.
generator:
  family: downtown      # downtown, cabinlake, neighborhood or venice
  seed: 1
  size_m: 0             # side of the square scene [m]; 0 = family default (400-750 m)
  raster_m: 1           # ground raster cell [m]
  object_density: 1     # multiplier on object counts
  tree_density: 1       # multiplier on tree counts
  distractors: true     # other-colour / other-type / look-alike objects near others
  min_altitude_m: 1     # flight volume floor [m]
  max_altitude_m: 60    # flight volume ceiling [m]
  border_m: 5           # flight volume margin inside the scene edge [m]
lidar:
  pattern: non_repetitive  # non_repetitive (Livox Mid-360-like) or spinning
  range_m: 10              # paper
  min_range_m: 0.1
  rays_per_scan: 20000
  rate_hz: 10
  min_elevation_deg: -7
  max_elevation_deg: 52
  beams: 16                # spinning only
  range_noise_m: 0
camera:
  width_px: 160
  height_px: 92            # square pixels at 90 x 60 deg
  hfov_deg: 90             # paper
  vfov_deg: 60             # paper
  rate_hz: 5
  max_depth_m: 300
  shadows: true
drone:
  v_max_m_s: 2.0           # paper
  a_max_m_s2: 1.5          # paper
  yaw_rate_max_rad_s: 0.9  # paper
  rate_hz: 100
  kp_position: 1.0
  kp_velocity: 3.0
  kp_yaw: 2.5
  radius_m: 0.3
spawn:
  altitude_m: 2.5
  min_distance_to_target_m: 40
  max_distance_to_target_m: 150
  clearance_m: 2.0
  max_attempts: 2000
