# Every key of the mission config with its default and meaning: `airhunt run --print-config` wrote it.
# Pass any subset with --config FILE; unknown keys and wrong types are errors naming the key.
# world.family and world.seed come from the episode (--world/--seed or --suite/--episode).
# sim.drone is the vehicle: its radius and limits also feed every planner and the ground truth (docs/mission.md).
world:  # world generator (family and seed come from the episode)
  family: downtown  # downtown, cabinlake, neighborhood or venice
  seed: 1  # generator seed
  size_m: 0  # side of the square scene [m]; 0 = family default
  raster_m: 1  # ground raster cell [m]
  object_density: 1  # multiplier on object counts
  tree_density: 1  # multiplier on tree counts
  distractors: true  # place other-colour and look-alike distractors
  min_altitude_m: 1  # flight volume floor [m]
  max_altitude_m: 60  # flight volume ceiling [m]
  border_m: 5  # flight volume margin inside the scene edge [m]
sim:  # simulated drone and sensors
  drone:  # the drone: dynamics, and the radius and limits every planner uses
    v_max_m_s: 2  # speed limit [m/s]
    a_max_m_s2: 1.5  # acceleration limit [m/s^2]
    yaw_rate_max_rad_s: 0.9  # yaw rate limit [rad/s]
    rate_hz: 100  # physics step rate [Hz]
    kp_position: 1  # position gain [1/s]
    kp_velocity: 3  # velocity gain [1/s]
    kp_yaw: 2.5  # yaw gain [1/s]
    radius_m: 0.3  # collision sphere radius [m]
  lidar:  # simulated LiDAR
    pattern: non_repetitive  # scan pattern; one of: non_repetitive, spinning
    range_m: 10  # maximum range [m]
    min_range_m: 0.1  # minimum range [m]
    rays_per_scan: 1500  # rays per scan
    rate_hz: 5  # scan rate [Hz]
    min_elevation_deg: -40  # lowest beam elevation [deg]
    max_elevation_deg: 19  # highest beam elevation [deg]
    beams: 16  # number of beams (spinning pattern)
    range_noise_m: 0  # Gaussian range noise sigma [m]
  camera:  # the three simulated RGB-D cameras
    width_px: 96  # image width [px]
    height_px: 56  # image height [px]
    hfov_deg: 90  # horizontal field of view [deg]
    vfov_deg: 60  # vertical field of view [deg]
    rate_hz: 2  # frame rate [Hz]
    max_depth_m: 120  # farthest surface rendered [m]
    shadows: false  # cast sun shadows
  spawn:  # start pose selection
    altitude_m: 2.5  # spawn height above ground [m]
    min_distance_to_target_m: 40  # closest horizontal distance to the target [m]
    max_distance_to_target_m: 150  # farthest horizontal distance to the target [m]
    clearance_m: 2  # free radius around the spawn [m]
    max_attempts: 2000  # sampling attempts before giving up
  ground_truth:  # ground-truth shortest path (SPL)
    cell_m: 2  # search lattice spacing [m]
    max_expansions: 400000  # A* expansion budget
maps:  # maps of the planning pathway
  occupancy:  # occupancy map
    resolution_m: 0.4  # voxel edge [m]
    prob_hit: 0.7  # occupancy probability of a voxel holding a return
    prob_miss: 0.4  # occupancy probability of a voxel a ray passed through
    clamp_min_prob: 0.12  # lower clamp of the occupancy probability
    clamp_max_prob: 0.97  # upper clamp of the occupancy probability
    occupied_threshold_prob: 0.5  # known voxels at or above are occupied
    early_stop_marked_voxels: 4  # a ray stops after this many consecutive voxels the scan already updated; 0 = exact
    change_log_max_updates: 1000  # updates the change log reaches back
  esdf:  # local ESDF for trajectory safety
    box_size_x_m: 14  # ESDF box edge along x [m]
    box_size_y_m: 14  # ESDF box edge along y [m]
    box_size_z_m: 6  # ESDF box edge along z [m]
    recenter_threshold_m: 1  # drone offset from the box centre that moves the box [m]
    unknown_is_occupied: false  # unknown voxels are obstacles (else free)
    max_distance_m: 10  # distances are clamped to +- this [m]
  value:  # semantic value map
    voxel_factor: 4  # value voxel edge in occupancy voxels: 1, 2, 4 or 8
    occlusion: depth  # what hides voxels from a keyframe: rays through the occupancy map, or the keyframe's depth image; one of: occupancy, depth
    occlusion_rays_x: 48  # occlusion ray grid columns
    occlusion_rays_y: 32  # occlusion ray grid rows
    occlusion_margin_voxels: 1  # visible depth beyond the first occupied entry [voxels]
    update_unknown_voxels: true  # give values to voxels the occupancy map never observed
    unobserved_value: 0  # value reported where confidence is 0
  depth_cameras:  # the cameras' depth in the occupancy map besides the LiDAR
    enabled: false  # integrate the cameras' depth into the occupancy map (false: LiDAR only, the paper)
    range_m: 25  # farthest depth return that marks a hit; farther ones clear the ray up to it [m]
    stride_px: 3  # every stride-th pixel in u and v becomes a ray
exploration:  # where to search next
  planner:  # SGCP exploration planner (strategy set by the method)
    clusters:  # semantic frontier clusters (paper V-A)
      tau_s: 0.2  # semantic similarity threshold of the region growing
      min_cluster_size: 8  # smaller groups of frontier voxels are no cluster
      max_cluster_extent_m: 14  # clusters longer than this along their PCA axis split [m]
      neighbourhood: 26  # growth connectivity: 6 or 26
    viewpoints:  # viewpoint generation (paper V-B)
      ring_radii_m: [3, 5, 7]  # candidate ring radii around the cluster centroid [m]
      angular_step_rad: 0.5235987755982988  # angle between candidates on a ring [rad]
      height_offsets_m: [0, 2]  # candidate heights relative to the centroid [m]
      flight_volume_min_m: [-375, -375, 0.5]  # viewpoints lie inside this box: min corner [m]
      flight_volume_max_m: [375, 375, 10]  # viewpoints lie inside this box: max corner [m]
      hfov_rad: 1.5707963267948966  # camera horizontal field of view for the gain [rad]
      vfov_rad: 1.0471975511965976  # camera vertical field of view for the gain [rad]
      max_range_m: 10  # camera range for the gain [m]
      unknown_occludes: true  # unknown voxels hide the frontier voxels behind them
      max_gain_samples: 48  # gain evaluated on about this many (hash-sampled) voxels
      max_viewpoints: 5  # viewpoints kept per cluster, best first
      min_gain_fraction: 0.5  # kept viewpoints reach this fraction of the prime gain
      gain_value_floor: 0.05  # added to each visible voxel's value in the gain
    costs:  # travel-time costs between viewpoints (paper V-C)
      astar_max_distance_m: 20  # pairs farther apart use the straight distance unchecked [m]
      cache_reuse_distance_m: 1  # a regenerated prime viewpoint that moved less than this keeps its cached costs [m]
      cache_reuse_yaw_rad: 0.5  # ... and turned less than this [rad]
      detour_factor: 1.5  # length estimate of blocked pairs without an A* path (x straight)
      direction_change_s_per_rad: 1.5  # from the current pose: added cost per radian between the velocity and the direction to a viewpoint, x speed / v_max [s/rad]
      path_search:  # A* settings
        resolution_m: 0.5  # A* grid resolution [m]
        unknown_policy: free  # how unobserved voxels are treated; one of: free, occupied
        heuristic_weight: 1.2  # A* heuristic inflation (1 = optimal)
        max_expansions: 5000  # node expansion budget
        time_budget_s: 0  # search time budget [s] (0 = none)
        line_of_sight_step_m: 0.2  # segment check step [m], finer than the map voxels
        shorten_path: true  # prune the voxel path by line of sight
        search_margin_m: 5  # search box margin around start and goal [m]
        allow_occupied_start: true  # accept a start inside the inflated margin
    tour:  # global tour and SOP (paper V-C)
      rho: 0.15  # value gap s_i - s_j above which cluster i must precede j
      sop_time_budget_s: 0.004  # SOP time budget [s] on the injected clock
      sop_max_iterations: 200  # SOP heuristic iteration cap (>= 1)
      sop_chain_max_arcs: 0  # depth-2 chains of the SOP candidate search, in average arcs (0 = off)
      sop_exact_max_nodes: 12  # SOP instances up to this size try the exact DP first
      sop_beam_max_width: 0  # widest beam construction of the SOP heuristic (0 = off)
      sop_polish: false  # polish new best orders of the SOP's candidate search with the SOP-3-exchange
      sop_max_segment_length: 20  # longest segment the SOP-3-exchange local search moves (0 = no limit)
      sop_warm_start: true  # start the SOP from the previous tour (TourProblem::initial_order)
      sop_greedy_starts: 1  # greedy constructions of the SOP heuristic (0 = only the warm start when there is one)
      sop_seed: 1  # SOP heuristic seed
    refinement:  # local viewpoint refinement (paper V-D)
      num_clusters: 3  # leading clusters of the tour whose viewpoints are refined
      enabled: true  # refine (false: the route is the prime viewpoints)
    two_stage_value_threshold: 0.5  # two-stage: clusters below this value are skipped
    dormant_retries_per_update: 4  # dormant clusters whose viewpoints are retried per update after a map change
    max_tour_clusters: 60  # receding horizon: clusters per tour, first those the strategy may visit first (sgcp: value within tour.rho of the best), then the nearest (0 = all)
  replan_period_s: 2  # re-plan the tour at least this often while searching [s]
  reached_distance_m: 1.5  # a goal this close is reached [m]
  pass_through_max_distance_m: 0  # fly through the goal without stopping when the route's next viewpoint is this close to it, ending there [m] (0 = off)
  min_goal_altitude_m: 3  # mission-made goals: lowest altitude [m]
  max_goal_altitude_m: 8  # mission-made goals: highest altitude [m]
  nothing_to_explore_after_s: 5  # end the search when no viewpoint was left to visit for this long of planning ticks [s]
  search_half_width_m: 0  # frontiers and viewpoints within this distance of the start in x and y [m] (0 = no search box)
  search_ring_start_radius_m: 20  # expanding search: tour only clusters within this distance of the start in x/y at first [m] (0 = no ring)
  search_ring_growth_m_s: 0.05  # expanding search: the ring's radius grows this fast from the first plan on [m/s]
  search_ring_step_m: 10  # expanding search: with no cluster left inside, the ring grows to the nearest one plus this [m]
  search_ring_admits_distinct_values: false  # expanding search: methods that read values also tour clusters beyond the ring valued more than rho above all inside
trajectory:  # trajectory planning
  search:  # A* front end
    resolution_m: 0.5  # A* grid resolution [m]
    unknown_policy: free  # how unobserved voxels are treated; one of: free, occupied
    heuristic_weight: 1.2  # A* heuristic inflation (1 = optimal)
    max_expansions: 200000  # node expansion budget
    time_budget_s: 0  # search time budget [s] (0 = none)
    line_of_sight_step_m: 0.1  # segment check step [m], finer than the map voxels
    shorten_path: true  # prune the voxel path by line of sight
    search_margin_m: 20  # search box margin around start and goal [m]
    allow_occupied_start: true  # accept a start inside the inflated margin
  optimizer:  # B-spline back end
    safety_margin_m: 0.8  # hard minimum obstacle distance of the drone centre [m]
    clearance_buffer_m: 0.3  # penalty starts this far beyond the margin [m]
    initial_speed_fraction: 0.75  # initial cruise speed / v_max
    initial_acceleration_fraction: 0.6  # initial acceleration / a_max
    control_point_spacing_m: 0.4  # nominal control point spacing [m]
    smoothness: jerk  # smoothness cost; one of: jerk, acceleration
    smoothness_weight: 1  # weight of the smoothness term
    clearance_weight: 20  # weight of the ESDF clearance term
    feasibility_weight: 20  # weight of the velocity/acceleration terms
    clearance_samples_per_span: 3  # curve samples per knot span for clearance
    max_iterations: 100  # objective evaluations per solve
    relative_tolerance: 1e-05  # L-BFGS relative tolerance on x and f
    lbfgs_memory: 8  # L-BFGS stored correction pairs
    max_time_reallocations: 8  # knot-span stretches when limits are exceeded
    limit_tolerance: 0.03  # relative tolerance on the limits in the final check
    check_step_s: 0.02  # dense final check step [s]
    time_budget_s: 0  # time budget [s] (0 = none)
    start_escape_time_s: 2  # time allowed to leave the margin from a start inside it [s]
    start_escape_slack_m: 0.05  # how much closer than the start the escape may come [m]
    warm_start_goal_tolerance_m: 0.05  # warm start only when it ends this close to the goal [m]
  yaw:  # yaw planning
    mode: along_path  # yaw strategy; one of: towards_goal, along_path
    sample_step_s: 0.05  # yaw profile step [s]
    min_heading_speed_m_s: 0.3  # speed below which travel direction is ignored [m/s]
    look_ahead_s: 0.5  # look-ahead on the trajectory for the travel direction [s]
    final_turn_time_factor: 1.3  # safety factor on the final turn's duration
  warm_start: true  # warm-start from the flown trajectory when the goal is unchanged
replan:  # replanning policy
  min_replan_interval_s: 0.5  # minimum time between non-urgent replans [s]
  collision_horizon_s: 3  # look-ahead of the collision check [s]
  collision_check_step_s: 0.05  # collision check sample step [s]
  collision_distance_m: 0.6  # obstacle distance counted as a collision [m]
  initial_backoff_s: 0.2  # first retry delay after a failure [s]
  backoff_factor: 2  # retry delay growth per failure
  max_backoff_s: 3  # longest retry delay [s]
  max_retries: 5  # retries before giving up
  braking_acceleration_fraction: 0.9  # braking deceleration / a_max
  braking_knot_span_s: 0.1  # knot span of the braking trajectory [s]
perception:  # keyframes and detection
  coverage:  # coverage-aware keyframes (Task 1)
    tau_cov: 0.5  # a frame joins only if its overlap with every kept keyframe is below this
    capacity: 5  # keyframes per Task-1 query
    timeout_s: 15  # fire with what is kept once the oldest keyframe is this old [s]
    min_visible_voxels: 20  # frames showing fewer voxels never join
  task:  # task-aware keyframes (Task 2)
    capacity: 3  # keyframes per Task-2 query
    timeout_s: 6  # fire with what is kept this long after the first keyframe joined [s]
    min_score: 0.3  # detections below this score do not make a frame task-aware
    replace_same_objects: true  # a frame showing the same objects as a kept keyframe replaces it when better instead of taking a slot
  objects:  # 3D object map
    association_distance_m: 3  # a detection farther than this from every object of its category starts a new object [m]
    min_score: 0  # detections below this score are not integrated
    max_keyframes_per_object: 32  # most keyframe ids kept per object
    position:  # 3D position from mask and depth
      min_points: 3  # fewest mask pixels with depth that give a position
      max_depth_m: 150  # mask pixels deeper than this are ignored [m]
  detector:  # simulated open-vocabulary detector
    max_detection_probability: 0.95  # detection probability in the best case
    full_range_m: 25  # range up to which distance does not lower the probability [m]
    max_range_m: 70  # range at which the probability reaches 0 [m]
    min_pixels: 6  # instances with fewer pixels are never detected
    full_pixels: 60  # instances with this many pixels are not penalised for size
    reference_width_px: 640  # camera width [px] the pixel thresholds refer to; frame pixel counts are scaled by (this / width)^2 (0 = no scaling)
    min_visible_fraction: 0.15  # visible fraction below which nothing is detected
    full_visible_fraction: 0.6  # visible fraction from which occlusion does not matter
    base_score: 0.85  # score of a best-case detection before noise
    score_noise_stddev: 0.06  # Gaussian noise on every score
    min_score: 0.05  # scores are clamped to [min_score, 1]
    lookalike_rate: 0.05  # probability a detected object is reported as a look-alike
    surface_confusion_rate: 0.04  # probability per region of fence / dark patch / stairs that it is reported as its look-alike
    hallucination_rate: 0.01  # probability of one hallucinated detection per frame
    false_positive_score: 0.45  # score of confusions and hallucinations before noise
  top_k: 3  # Task 0: number of relevant categories
  visibility_stride_px: 3  # pixel stride for a frame's visible-voxel set
  value_d_max_m: 50  # d_max of the value confidence [m]
  max_task1_in_flight: 2  # Task-1 queries in flight at most
  min_task1_interval_s: 10  # at least this long between Task-1 queries [s]
  min_task2_interval_s: 4  # at least this long between Task-2 queries [s]
  secondary_task2_interval_s: 15  # Task 2: batches with only look-alike categories wait this long after the previous query [s]
  confirm_view_timeout_s: 6  # confirmation on arrival: wait this long for a close frame showing the object [s]
  clear_views_to_reject: 6  # confirmation on arrival: clear close views without a detection that reject the verified object (0 = never)
  clear_view_max_distance_m: 20  # a view of the verified object's estimate counts as clear only this close [m]
  rejudge_area_factor: 2  # Task 2 asks about an object again only with a box this many times larger than before
  task2_min_views: 1  # Task 2 asks about an object only once this many camera frames have detected it (1 = at once)
  task2_single_view_score: 1  # an object with a detection scoring above this goes to Task 2 after one view (1 = never)
  task2_reserve_queries: 8  # Task 1 leaves the last this-many queries to Task 2
  pace_task1_to_horizon: true  # spread Task-1 queries over the time left before the episode's limit
  vlm_failures_to_fall_back: 3  # failed VLM answers in a row before the fallback: Task 0 -> the instruction's words, hovering methods keep flying (0 = never)
vlm:  # vision-language model
  backend: simulated  # simulated | openai
  dispatcher:  # VLM request dispatcher
    worker_threads: 2  # threads running a blocking (HTTP) back end
    failure_backoff_s: 2  # after a failed query the next is sent this much later, doubling per failure in a row [s]
    max_failure_backoff_s: 60  # cap on that wait [s]
  simulated:  # in-process simulated VLM
    task0_latency:  # Task 0 latency model
      median_s: 1.5  # median latency of the log-normal body [s]
      log_sigma: 0.2  # sigma of log(latency)
      tail_probability: 0.02  # chance of a slow answer
      tail_min_s: 3  # slow answers are uniform in [tail_min_s, tail_max_s] [s]
      tail_max_s: 6  # upper end of slow answers [s]
      max_s: 10  # hard cap on any latency [s]
    task1_latency:  # Task 1 latency model
      median_s: 3.5  # median latency of the log-normal body [s]
      log_sigma: 0.1  # sigma of log(latency)
      tail_probability: 0.05  # chance of a slow answer
      tail_min_s: 6  # slow answers are uniform in [tail_min_s, tail_max_s] [s]
      tail_max_s: 10  # upper end of slow answers [s]
      max_s: 10  # hard cap on any latency [s]
    task2_latency:  # Task 2 latency model
      median_s: 4.5  # median latency of the log-normal body [s]
      log_sigma: 0.08  # sigma of log(latency)
      tail_probability: 0.05  # chance of a slow answer
      tail_min_s: 6.5  # slow answers are uniform in [tail_min_s, tail_max_s] [s]
      tail_max_s: 10  # upper end of slow answers [s]
      max_s: 10  # hard cap on any latency [s]
    value_noise_stddev: 0.08  # Task 1: Gaussian noise on every value
    named_surface_affinity: 0.95  # Task 1: affinity of a surface the instruction names
    unnamed_surface_factor: 0.6  # Task 1: other surfaces' affinity is scaled by this when the instruction names surfaces
    related_object_bonus: 0.15  # Task 1: bonus x affinity per related object in view
    target_in_view_value: 0.9  # Task 1: least value of an image showing the target category
    min_object_pixels: 4  # instances with fewer pixels go unnoticed
    no_evidence_value: 0.2  # Task 1: value of an image without labels or ground
    named_surface_presence_share: 0  # Task 1: a named surface covering this share of the ground pixels counts as fully present (0 = off)
    comparative_weight: 0.5  # Task 1: weight of the image's rank in its query (0 = each image scored on its own)
    comparative_low: 0.1  # Task 1: rank score of the least promising image of a query
    comparative_high: 0.9  # Task 1: rank score of the most promising image of a query
    reference_width_px: 640  # Task 2: apparent sizes are pixel counts rescaled to an image this wide (same field of view) [px]
    small_apparent_px: 30  # Task 2: apparent size of view quality 0 [px]
    large_apparent_px: 2000  # Task 2: apparent size of view quality 1 [px]
    p_correct: 0.95  # Task 2: probability of picking a present true match seen large
    p_correct_small: 0.6  # Task 2: the same, seen small
    p_confusable_lookalike: 0.35  # Task 2: share of look-alike instances that confuse the model (drawn once per episode)
    p_confusable_near_miss: 0.3  # Task 2: share of colour/type near-miss instances that confuse the model (drawn once per episode)
    p_fooled_small: 0.5  # Task 2: per query, a confusable candidate seen small fools it
    p_fooled_large: 0.03  # Task 2: per query, a confusable candidate seen large fools it
    p_false_positive: 0.02  # Task 2: naming an unrelated candidate when nothing matches
    assumed_hfov_deg: 90  # Task 2 with a distance limit (rec-task2): the camera width the model assumes to judge distance [deg]
    distance_log_sigma: 0.35  # Task 2 with a distance limit (rec-task2): log-normal error of the model's distance judgement
  affinity_file: ""  # simulated VLM affinity table; empty = data/affinity/affinity.yaml
  openai:  # OpenAI-compatible server (backend: openai)
    base_url: https://dashscope.aliyuncs.com/compatible-mode/v1  # OpenAI-compatible API root, without /chat/completions
    model: qwen-vl-max  # model name, e.g. qwen-vl-max
    api_key_env: DASHSCOPE_API_KEY  # name of the environment variable holding the API key (read by the app)
    temperature: 0  # sampling temperature [0, 2]
    max_tokens: 512  # reply token cap; 0 = server default
    json_response_format: true  # send response_format {type: json_object}
    image_format: jpeg  # how images are encoded in the data URLs; one of: png, jpeg
    jpeg_quality: 85  # JPEG quality [1, 100]
    max_image_side_px: 1024  # downscale images to fit this side [px]; 0 = never
    connect_timeout_s: 5  # connection timeout per attempt [s]
    request_timeout_s: 30  # whole-transfer timeout per attempt [s]
    max_attempts: 3  # attempts per query, retries included
    initial_backoff_s: 1  # wait before the second attempt [s]
    backoff_multiplier: 2  # growth factor of successive waits
    max_backoff_s: 8  # cap on one wait [s]
    retry_on_timeout: true  # retry attempts that timed out
    max_response_bytes: 4194304  # cap on a reply body [bytes]
mission:  # the mission itself
  success_radius_m: 5  # success: stop within this distance of the target [m]
  max_vlm_queries: 50  # VLM query budget per episode
  sim_time_limit_s: 600  # simulated-time limit [s]
  executor: sim  # sim: simulated time, as fast as possible; realtime: wall-clock time (real VLMs); one of: sim, realtime
  planning_rate_hz: 10  # planning pathway tick rate [Hz]
  initial_rotation_rad: 6.283185307179586  # initialisation: rotate this much in place [rad]
  initial_climb_to_m: 0  # initialisation: climb straight up to this altitude before rotating [m] (0 = rotate where it starts)
  stop_speed_m_s: 0.1  # slower than this counts as stopped [m/s]
  goal_standoff_m: 2.5  # navigation goal distance from the target centre [m]
  approach_min_altitude_m: 1.5  # the navigation goal beside the verified object may be this low (known free space) [m]
  naive_async_step_m: 12  # naive-async: length of one VLM-commanded move [m]
  rec_task2_period_s: 5  # rec-task2: a raw frame to the VLM this often [s]
  confirm_on_arrival: true  # our addition: a close-view Task 2 confirms the verified object on arrival (false = the paper)
  confirm_view_distance_m: 7.5  # the confirmation's close frame is taken at most this far from the object [m]
  confirm_view_max_time_s: 30  # seek the confirmation viewpoint at most this long, then confirm from the final goal [s]
  nav_lookahead_m: 10  # toward a verified object in unknown surroundings: waypoints this far along an optimistic path [m]
  trajectory_sample_s: 0.5  # result trajectory sample period [s]
diagnostics:  # ground-truth instruments for diagnosing the search; off in every method comparison
  oracle_value: false  # GROUND TRUTH, a diagnostic, never a method: Task 1 scored by how squarely each keyframe's camera faces the target (the value map of a perfect VLM; harness/oracle_value_vlm.hpp)
  oracle_value_exponent: 2  # oracle score = floor + (ceiling - floor) * ((1 + cos a) / 2)^exponent, a = camera axis to target bearing
  oracle_value_floor: 0.05  # oracle score of a camera facing away from the target
  oracle_value_ceiling: 0.95  # oracle score of a camera facing the target
