// airhunt_node: the mission core (mission::Mission) as a ROS 1 node. It translates messages only
// (airhunt/ros/conversions.hpp); the mission decides. Topics, frames and parameters: README.md
// ("Running the ROS node"). Single-threaded: every callback and timer runs on the ros::spin thread,
// so the mission needs no locking (the OpenAI back end's workers hand answers back through the
// dispatcher's queue).

#include <ros/ros.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/data_path.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/harness/episode_config.hpp"
#include "airhunt/mission/event_sink.hpp"
#include "airhunt/mission/mission.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "airhunt/reasoning/prompt_template.hpp"
#include "airhunt/ros/conversions.hpp"
#include "airhunt/ros/odometry_history.hpp"
#include "airhunt/ros/static_transforms.hpp"
#include "airhunt/ros/topic_detector.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::ros1 {
namespace {

// Mission time: ROS time (sim time under the bridge's /clock) since the mission started.
class MissionClock final : public Clock {
 public:
  void Start(double t0_s) { t0_s_ = t0_s; }
  [[nodiscard]] double NowSeconds() const override { return ::ros::Time::now().toSec() - t0_s_; }
  [[nodiscard]] double ToMission(const ::ros::Time& stamp) const { return stamp.toSec() - t0_s_; }

 private:
  double t0_s_ = 0.0;
};

struct CameraMount {
  std::string name;
  double yaw_rad = 0.0;
};

struct FrameParts {
  msg::Image::ConstPtr rgb, depth, labels;
  std::vector<perception::Detection> detections;
  bool have_detections = false;
};

class AirhuntNode {
 public:
  AirhuntNode() : pnh_("~") {}

  bool Init() {
    std::string config_file, method_name;
    pnh_.param<std::string>("config", config_file, "");
    pnh_.param<std::string>("method", method_name, "airhunt");
    pnh_.param<std::string>("vlm", vlm_, "simulated");
    pnh_.param("control_rate_hz", control_rate_hz_, 50.0);
    pnh_.param("detection_timeout_s", detection_timeout_s_, 0.5);
    pnh_.param("use_labels", use_labels_, vlm_ == "simulated");
    pnh_.param("wait_for_detections", wait_for_detections_, true);
    pnh_.param("acceleration_from_velocity", acceleration_from_velocity_, true);
    if (!config_file.empty()) {
      Result<harness::EpisodeConfig> loaded = harness::LoadEpisodeConfig(config_file);
      if (!loaded.ok()) return Fail(loaded.status().ToString());
      config_ = std::move(*loaded);
    }
    Result<mission::Method> method = mission::ParseMethod(method_name);
    if (!method.ok()) return Fail("~method: " + method.status().ToString());
    method_ = *method;
    double limit_s = config_.mission.sim_time_limit_s;
    pnh_.param("time_limit_s", limit_s, limit_s);
    config_.mission.sim_time_limit_s = limit_s;
    int max_queries = config_.mission.max_vlm_queries;
    pnh_.param("max_vlm_queries", max_queries, max_queries);
    config_.mission.max_vlm_queries = max_queries;
    pnh_.param("drone_radius_m", drone_radius_m_, config_.sim.drone.radius_m);
    pnh_.param("camera_vfov_deg", vfov_deg_, config_.sim.camera.vfov_deg);
    pnh_.param("lidar_range_m", lidar_range_m_, config_.sim.lidar.range_m);
    std::vector<double> vmin, vmax;
    pnh_.param("flight_volume_min", vmin, std::vector<double>{});
    pnh_.param("flight_volume_max", vmax, std::vector<double>{});
    if (vmin.size() == 3 && vmax.size() == 3) {
      volume_ = Aabb{Vec3d(vmin[0], vmin[1], vmin[2]), Vec3d(vmax[0], vmax[1], vmax[2])};
    }
    cameras_ = {{"front", 0.0}, {"left", 0.5 * M_PI}, {"right", -0.5 * M_PI}};
    if (vlm_ == "simulated") {
      // The world comes with the bridge's parameters (sim/*), read when the mission starts.
      config_.mission.executor = mission::ExecutorKind::kSim;
      config_.vlm.backend = "simulated";
    } else if (vlm_ == "openai") {
      config_.mission.executor = mission::ExecutorKind::kRealTime;
      config_.vlm.backend = "openai";
      std::string url, model;
      pnh_.param<std::string>("vlm_url", url, config_.vlm.openai.base_url);
      pnh_.param<std::string>("vlm_model", model, config_.vlm.openai.model);
      config_.vlm.openai.base_url = url;
      config_.vlm.openai.model = model;
    } else {
      return Fail("~vlm = '" + vlm_ + "': must be simulated or openai");
    }
    if (!volume_ && vlm_ != "simulated") {
      return Fail("~flight_volume_min / ~flight_volume_max: [x, y, z] each, in the map frame [m]");
    }
    if (const std::string why = config_.Validate(); !why.empty()) return Fail("config: " + why);

    // No Nagle on the small 100 Hz odometry messages: batched, they arrived up to 0.1 s (sim)
    // after the clouds and images taken at their stamps (issue 22).
    sub_odom_ = nh_.subscribe("odometry", 50, &AirhuntNode::OnOdometry, this, ::ros::TransportHints().tcpNoDelay());
    sub_cloud_ = nh_.subscribe("lidar/points", 5, &AirhuntNode::OnCloud, this);
    sub_instruction_ = nh_.subscribe("instruction", 1, &AirhuntNode::OnInstruction, this);
    sub_detections_ = nh_.subscribe("detections", 20, &AirhuntNode::OnDetections, this);
    // The cameras' mounts: base_link -> the images' frame_id on /tf_static (latched).
    sub_tf_static_ = nh_.subscribe<msg::TFMessage>("/tf_static", 10, [this](const msg::TFMessage::ConstPtr& m) {
      if (Status s = mounts_.Add(*m); !s.ok()) Reject("/tf_static", s);
    });
    for (const CameraMount& c : cameras_) {
      const std::string base = "camera/" + c.name + "/";
      const std::string name = c.name;
      subs_.push_back(nh_.subscribe<msg::Image>(base + "image", 5, [this, name](const msg::Image::ConstPtr& m) {
        OnImage(name, "image", m);
      }));
      subs_.push_back(nh_.subscribe<msg::Image>(base + "depth", 5, [this, name](const msg::Image::ConstPtr& m) {
        OnImage(name, "depth", m);
      }));
      subs_.push_back(nh_.subscribe<msg::CameraInfo>(
          base + "camera_info", 5, [this, name](const msg::CameraInfo::ConstPtr& m) { info_[name] = m; }));
      if (use_labels_) {
        subs_.push_back(nh_.subscribe<msg::Image>(base + "labels", 5, [this, name](const msg::Image::ConstPtr& m) {
          OnImage(name, "labels", m);
        }));
      }
    }
    pub_setpoint_ = nh_.advertise<msg::MultiDOFJointTrajectory>("setpoint", 10);
    pub_values_ = nh_.advertise<msg::PointCloud2>("value_map", 1);
    pub_markers_ = nh_.advertise<msg::MarkerArray>("plan_markers", 1);
    pub_state_ = nh_.advertise<msg::String>("mission_state", 10, /*latch=*/true);
    pub_categories_ = nh_.advertise<msg::String>("detector/categories", 1, /*latch=*/true);
    control_timer_ = nh_.createTimer(::ros::Duration(1.0 / control_rate_hz_), &AirhuntNode::OnControl, this);
    plan_timer_ = nh_.createTimer(::ros::Duration(1.0 / config_.mission.planning_rate_hz), &AirhuntNode::OnPlan, this);
    viz_timer_ = nh_.createTimer(::ros::Duration(1.0), &AirhuntNode::OnViz, this);
    state_timer_ = nh_.createTimer(::ros::Duration(0.5), [this](const ::ros::TimerEvent&) { PublishState(); });
    PublishState();
    ROS_INFO("airhunt_node: method %s, VLM %s; waiting for odometry and an instruction", method_name.c_str(), vlm_.c_str());
    return true;
  }

 private:
  bool Fail(const std::string& why) {
    ROS_FATAL("airhunt_node: %s", why.c_str());
    return false;
  }
  void Reject(const std::string& topic, const Status& s) {
    ++rejected_[topic];
    // Throttled per topic (ROS_WARN_THROTTLE throttles per call site): one bad source must not
    // hide another's warnings.
    const double now = ::ros::WallTime::now().toSec();
    double& last = last_warning_s_[topic];
    if (now - last < 2.0) return;
    last = now;
    ROS_WARN("airhunt_node: rejected a message on %s (%d so far): %s", topic.c_str(), rejected_[topic],
             s.message().c_str());
  }

  void OnOdometry(const msg::Odometry::ConstPtr& msg) {
    const double t = mission_ ? clock_.ToMission(msg->header.stamp) : 0.0;
    Result<mission::VehicleState> state = VehicleStateFromOdometry(*msg, t);
    if (!state.ok()) return Reject(sub_odom_.getTopic(), state.status());
    // The planner starts from the vehicle's acceleration, which odometry does not carry.
    if (acceleration_from_velocity_) state->a_W = odometry_.AccelerationAt(msg->header.stamp.toSec(), state->v_W);
    latest_state_ = *state;
    odometry_.Add(msg->header.stamp.toSec(), *state);
    if (mission_) mission_->OnVehicleState(*state);
    ProcessClouds();
    TryAssemble();
  }

  void OnCloud(const msg::PointCloud2::ConstPtr& msg) {
    if (!mission_ || !latest_state_) return;
    clouds_.push_back(msg);
    ProcessClouds();
  }

  // The rays start where the LiDAR was at the cloud's stamp, so a cloud waits for the odometry
  // of its stamp (up to odometry_wait_s_), oldest first (issue 22: taken from the latest
  // odometry, the origins were up to 15 cm off in the ci suite's neighborhood-00).
  void ProcessClouds() {
    const double now = ::ros::Time::now().toSec();
    while (!clouds_.empty() && mission_) {
      const msg::PointCloud2::ConstPtr msg = clouds_.front();
      const double stamp = msg->header.stamp.toSec();
      if (!odometry_.Covers(stamp) && now - stamp <= odometry_wait_s_ && clouds_.size() <= 5) return;
      clouds_.pop_front();
      Result<map::Scan> scan = ScanAtStamp(*msg, odometry_, static_cast<float>(lidar_range_m_));
      if (!scan.ok()) {
        Reject(sub_cloud_.getTopic(), scan.status());
        continue;
      }
      mission_->OnScan(clock_.ToMission(msg->header.stamp), *scan);
    }
  }

  void OnInstruction(const msg::String::ConstPtr& msg) {
    if (msg->data.empty()) return Reject(sub_instruction_.getTopic(), InvalidArgument("data: empty instruction"));
    if (mission_) {
      ROS_WARN_THROTTLE(5.0, "airhunt_node: a mission is running; the new instruction is ignored");
      return;
    }
    instruction_ = msg->data;
  }

  void OnDetections(const msg::String::ConstPtr& msg) {
    Result<DetectionsMessage> d = DetectionsFromJson(msg->data);
    if (!d.ok()) return Reject(sub_detections_.getTopic(), d.status());
    FrameParts& parts = pending_[Key(d->stamp_s)][d->camera];
    parts.detections = std::move(d->detections);
    parts.have_detections = true;
    TryAssemble();
  }

  void OnImage(const std::string& camera, const char* kind, const msg::Image::ConstPtr& msg) {
    if (Status s = CheckImageMessage(*msg, kind); !s.ok()) {
      return Reject(nh_.resolveName("camera/" + camera + "/" + kind), s);
    }
    FrameParts& parts = pending_[Key(msg->header.stamp.toSec())][camera];
    if (std::string(kind) == "image") parts.rgb = msg;
    else if (std::string(kind) == "depth") parts.depth = msg;
    else parts.labels = msg;
    TryAssemble();
  }

  // Stamps as integer milliseconds (the images and detections of a frame carry the same stamp).
  static std::int64_t Key(double stamp_s) { return std::llround(stamp_s * 1000.0); }

  // Hands every complete set of frames (all cameras' image, depth, labels when used, and their
  // detections, or the detection timeout passed) to the mission, oldest first.
  void TryAssemble() {
    const double now = ::ros::Time::now().toSec();
    while (!pending_.empty()) {
      auto it = pending_.begin();
      const double stamp = it->first / 1000.0;
      bool images = true, detections = true;
      for (const CameraMount& c : cameras_) {
        const auto p = it->second.find(c.name);
        if (p == it->second.end() || !p->second.rgb || !p->second.depth || (use_labels_ && !p->second.labels)) {
          images = false;
        } else if (!p->second.have_detections) {
          detections = false;
        }
      }
      const bool timed_out = now - stamp > detection_timeout_s_;
      if (!images && !timed_out) {
        // A newer complete stamp makes this one stale.
        if (pending_.size() > 8) pending_.erase(it);
        return;
      }
      if (images && !detections && wait_for_detections_ && !timed_out && mission_ && !mission_->categories().empty()) return;
      // The camera poses are the odometry's at the images' stamp: wait for it (as clouds do).
      if (images && !odometry_.Covers(stamp) && now - stamp <= odometry_wait_s_) return;
      if (images) ProcessFrames(stamp, it->second);
      pending_.erase(it);
    }
  }

  // The optical frame's pose: from its mount on /tf_static when TF has base_link -> frame_id,
  // else the fixed mount (level, at the body origin, facing c.yaw_rad). Said once per camera.
  Iso3d CameraPose(const CameraMount& c, const std::string& frame_id, const PoseYaw& X_WB) {
    const std::optional<Iso3d> X_BC = mounts_.Lookup(kBaseFrame, frame_id);
    if (mount_source_[c.name] != (X_BC ? 1 : 2)) {
      mount_source_[c.name] = X_BC ? 1 : 2;
      if (X_BC) {
        ROS_INFO("airhunt_node: camera %s: mount from TF (%s -> %s)", c.name.c_str(), kBaseFrame, frame_id.c_str());
      } else {
        ROS_WARN("airhunt_node: camera %s: no TF %s -> '%s' on /tf_static; fixed level mount at %.0f deg", c.name.c_str(),
                 kBaseFrame, frame_id.c_str(), c.yaw_rad * 180.0 / M_PI);
      }
    }
    return X_BC ? CameraPoseFromMount(X_WB, *X_BC) : CameraPoseFromBody(X_WB, c.yaw_rad, Vec3d::Zero());
  }

  void ProcessFrames(double stamp_s, std::map<std::string, FrameParts>& parts) {
    if (!mission_) return;
    const std::optional<mission::VehicleState> at = odometry_.At(stamp_s);
    if (!at) return Reject("camera/*", InvalidArgument("no odometry within 0.1 s of the images' stamp"));
    const PoseYaw X_WB = at->Pose();
    const double t = clock_.ToMission(::ros::Time(stamp_s));
    std::vector<perception::CameraFrame> frames;
    for (const CameraMount& c : cameras_) {
      FrameParts& p = parts[c.name];
      const auto info = info_.find(c.name);
      if (info == info_.end()) return Reject("camera/" + c.name + "/camera_info", InvalidArgument("none received yet"));
      Result<perception::CameraFrame> f = CameraFrameFromImages(c.name, t, *p.rgb, *p.depth, *info->second,
                                                                CameraPose(c, p.rgb->header.frame_id, X_WB),
                                                                use_labels_ ? p.labels.get() : nullptr);
      if (!f.ok()) return Reject("camera/" + c.name, f.status());
      detector_.Set(c.name, t, std::move(p.detections));
      frames.push_back(std::move(*f));
    }
    mission_->OnCameraFrames(t, frames);
    PublishCategories();
  }

  // The simulated VLM reads the frames' labels and knows the world's objects' appearance: it needs
  // the bridge's world (family, seed, size), and the episode's limits, from the bridge's sim/*.
  bool LoadSimWorld() {
    std::string family, seed, run_seed = "1";
    int max_queries = config_.mission.max_vlm_queries;
    double size_m = 0.0, limit_s = config_.mission.sim_time_limit_s;
    if (!nh_.getParam("sim/world_family", family) || !nh_.getParam("sim/world_seed", seed)) {
      ROS_FATAL("airhunt_node: ~vlm simulated needs the bridge's sim/world_family and sim/world_seed parameters");
      return false;
    }
    nh_.getParam("sim/world_size_m", size_m);
    nh_.getParam("sim/run_seed", run_seed);
    nh_.getParam("sim/time_limit_s", limit_s);
    nh_.getParam("sim/max_vlm_queries", max_queries);
    try {
      run_seed_ = std::stoull(run_seed);
      config_.world.seed = std::stoull(seed);
    } catch (const std::exception&) {
      ROS_FATAL("airhunt_node: sim/world_seed '%s' / sim/run_seed '%s': not integers", seed.c_str(), run_seed.c_str());
      return false;
    }
    config_.mission.sim_time_limit_s = limit_s;
    config_.mission.max_vlm_queries = max_queries;
    config_.world.family = family;
    if (size_m > 0.0) config_.world.size_m = size_m;
    Result<world::Scene> scene = world::GenerateScene(config_.world);
    if (!scene.ok()) {
      ROS_FATAL("airhunt_node: world: %s", scene.status().ToString().c_str());
      return false;
    }
    scene_ = std::make_unique<world::Scene>(std::move(*scene));
    if (!volume_) volume_ = scene_->flight_volume.AsAabb();
    return true;
  }

  void StartMission() {
    if (vlm_ == "simulated" && !scene_ && !LoadSimWorld()) {
      ::ros::shutdown();
      return;
    }
    mission::MissionSetup setup;
    setup.instruction = instruction_;
    setup.method = method_;
    setup.start_W = latest_state_->Pose();
    setup.flight_volume_W = *volume_;
    // The vehicle's limits from the config (sim.drone), then the node's own radius and camera
    // parameters on top: the one place the planners' limits come from (issue 22 step 3).
    harness::SetVehicle(config_, &setup);
    setup.drone_radius_m = drone_radius_m_;
    setup.camera_vfov_deg = vfov_deg_;
    std::unique_ptr<reasoning::VlmBackend> backend;
    if (vlm_ == "simulated") {
      const std::string affinity_file =
          config_.affinity_file.empty() ? DataFilePath("affinity/affinity.yaml") : config_.affinity_file;
      Result<sim::AffinityTable> affinity = sim::LoadAffinityTableFile(affinity_file);
      if (!affinity.ok()) {
        ROS_FATAL("airhunt_node: %s", affinity.status().ToString().c_str());
        ::ros::shutdown();
        return;
      }
      backend = std::make_unique<sim::SimulatedVlm>(config_.simulated_vlm, RngStreams(run_seed_).Stream("vlm").Next(),
                                                    sim::BuildAppearanceTable(*scene_), std::move(*affinity));
    } else {
      std::string prompts_dir;
      pnh_.param<std::string>("prompts", prompts_dir, DataFilePath("prompts"));
      Result<reasoning::PromptSet> prompts = reasoning::LoadPromptSet(prompts_dir);
      if (!prompts.ok()) {
        ROS_FATAL("airhunt_node: ~prompts: %s", prompts.status().ToString().c_str());
        ::ros::shutdown();
        return;
      }
      // The node, not the library, reads the key from the environment (STYLE.md habit 1).
      const char* key = std::getenv(config_.vlm.openai.api_key_env.c_str());
      backend = std::make_unique<reasoning::OpenAiCompatibleVlm>(config_.vlm.openai, *prompts, key ? key : "", wall_);
    }
    events_ = std::make_unique<mission::EventSink>(
        [](const mission::EpisodeEvent& e) {
          if (e.kind == "state" || e.kind == "verified" || e.kind == "confirmed" || e.kind == "rejected" ||
              e.kind == "collision" || e.kind == "map_error") {
            ROS_INFO("airhunt_node: t = %.1f s %s %s", e.t_s, e.kind.c_str(), e.payload.dump().c_str());
          }
        },
        nullptr);
    clock_.Start(::ros::Time::now().toSec());
    Result<std::unique_ptr<mission::Mission>> m = mission::Mission::Create(
        config_, setup, std::move(backend), &detector_, clock_, wall_, events_.get());
    if (!m.ok()) {
      ROS_FATAL("airhunt_node: %s", m.status().ToString().c_str());
      ::ros::shutdown();
      return;
    }
    mission_ = std::move(*m);
    mission::VehicleState s = *latest_state_;
    s.t_s = 0.0;
    mission_->OnVehicleState(s);
    ROS_INFO("airhunt_node: mission started: '%s' from (%.1f, %.1f, %.1f)", instruction_.c_str(), s.p_W.x(), s.p_W.y(),
             s.p_W.z());
    (void)mission_->Tick(0.0);  // Task 0 goes out at once
  }

  void OnPlan(const ::ros::TimerEvent&) {
    if (!mission_) {
      if (latest_state_ && !instruction_.empty()) StartMission();
      return;
    }
    if (mission_->ending()) return;
    const mission::MissionCommand c = mission_->Tick(clock_.NowSeconds());
    if (c.ending) {
      ROS_INFO("airhunt_node: mission ended: %s", mission::EndingName(*c.ending));
      PublishState();
    }
  }

  void OnControl(const ::ros::TimerEvent&) {
    ProcessClouds();
    TryAssemble();
    if (!mission_) return;
    const double t = clock_.NowSeconds();
    if (const std::optional<double> next = mission_->NextAnswerTime(); next && *next <= t) mission_->PollAnswers(t);
    const mission::FlightSetpoint s = mission_->Setpoint(t, 1.0 / control_rate_hz_);
    pub_setpoint_.publish(TrajectoryFromSetpoint(s, ::ros::Time::now()));
  }

  void OnViz(const ::ros::TimerEvent&) {
    if (!mission_) return;
    const ::ros::Time now = ::ros::Time::now();
    if (mission_->values().update_counter() != values_published_ && pub_values_.getNumSubscribers() > 0) {
      values_published_ = mission_->values().update_counter();
      pub_values_.publish(PointCloud2FromValueMap(mission_->values(), now));
    }
    pub_markers_.publish(MarkersFromPlan(mission_->clusters(), mission_->vehicle().Pose(), mission_->tour(), now));
  }

  void PublishCategories() {
    if (!mission_ || mission_->categories() == categories_) return;
    categories_ = mission_->categories();
    msg::String msg;
    msg.data = nlohmann::json{{"categories", categories_}}.dump();
    pub_categories_.publish(msg);
  }

  void PublishState() {
    nlohmann::json j;
    j["started"] = mission_ != nullptr;
    j["instruction"] = instruction_;
    j["rejected"] = rejected_;
    if (mission_) {
      j["t_s"] = clock_.NowSeconds();
      j["phase"] = mission::PhaseName(mission_->phase());
      j["ending"] = mission_->ending() ? nlohmann::json(mission::EndingName(*mission_->ending())) : nlohmann::json(nullptr);
      j["vlm_queries"] = mission_->dispatcher().queries_used();
      j["vlm_errors"] = reasoning::ToJson(mission_->dispatcher().error_counts());
      j["categories"] = mission_->categories();
      if (const auto& v = mission_->verified()) {
        j["verified"] = {{"object_id", v->object_id}, {"detection_id", v->detection_id},
                         {"p", {v->p_W.x(), v->p_W.y(), v->p_W.z()}}};
      } else {
        j["verified"] = nullptr;
      }
      if (const auto& g = mission_->goal()) j["goal"] = {g->p_W.x(), g->p_W.y(), g->p_W.z(), g->yaw_rad};
    }
    msg::String msg;
    msg.data = j.dump();
    pub_state_.publish(msg);
  }

  ::ros::NodeHandle nh_, pnh_;
  harness::EpisodeConfig config_;
  mission::Method method_ = mission::Method::kAirHunt;
  std::string vlm_;
  double control_rate_hz_ = 50.0, detection_timeout_s_ = 0.5;
  bool use_labels_ = true, wait_for_detections_ = true, acceleration_from_velocity_ = true;
  double drone_radius_m_ = 0.3, vfov_deg_ = 60.0, lidar_range_m_ = 10.0;
  std::optional<Aabb> volume_;
  std::uint64_t run_seed_ = 1;
  std::vector<CameraMount> cameras_;
  std::unique_ptr<world::Scene> scene_;
  MissionClock clock_;
  SteadyClock wall_;
  TopicDetector detector_;
  std::unique_ptr<mission::EventSink> events_;
  std::unique_ptr<mission::Mission> mission_;
  std::optional<mission::VehicleState> latest_state_;
  OdometryHistory odometry_;  // by stamp: the pose each cloud and image was taken from
  std::deque<msg::PointCloud2::ConstPtr> clouds_;  // waiting for the odometry of their stamp
  double odometry_wait_s_ = 0.1;  // [s] of ROS time; then the newest odometry within max_gap_s serves
  std::string instruction_;
  std::map<std::int64_t, std::map<std::string, FrameParts>> pending_;
  std::map<std::string, msg::CameraInfo::ConstPtr> info_;
  std::map<std::string, int> rejected_;
  std::map<std::string, double> last_warning_s_;
  std::vector<std::string> categories_;
  std::uint64_t values_published_ = 0;
  ::ros::Subscriber sub_odom_, sub_cloud_, sub_instruction_, sub_detections_, sub_tf_static_;
  StaticTransforms mounts_;                   // /tf_static: the cameras' mounts
  std::map<std::string, int> mount_source_;  // per camera: 1 TF, 2 fixed (logged on change)
  std::vector<::ros::Subscriber> subs_;
  ::ros::Publisher pub_setpoint_, pub_values_, pub_markers_, pub_state_, pub_categories_;
  ::ros::Timer control_timer_, plan_timer_, viz_timer_, state_timer_;
};

}  // namespace
}  // namespace airhunt::ros1

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "airhunt_node");
  airhunt::ros1::AirhuntNode node;
  if (!node.Init()) return 2;
  ::ros::spin();
  return 0;
}
