// airhunt_sim_bridge: our simulator behind ROS topics, so the node (airhunt_node) runs end to end
// here. It owns simulated time (/clock), flies the simulated drone from the node's setpoints,
// publishes odometry, the registered LiDAR cloud, the three cameras (image, depth, camera_info and
// the simulation-only labels) and the simulated detector's detections (the JSON convention of
// conversions.hpp, for the categories the node asks for), and scores the episode with the
// harness's ground truth when the node's mission ends. It prints the result as `airhunt run
// --json` does (one JSON object on stdout) and writes it to ~result_file.

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/bench/mission_episode.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/harness/ground_truth_detector.hpp"
#include "airhunt/harness/simulated_lidar.hpp"
#include "airhunt/ros/conversions.hpp"
#include "airhunt/ros/seed_param.hpp"
#include "airhunt/ros/static_transforms.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/collision.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/lidar.hpp"

namespace airhunt::ros1 {
namespace {

// ROS time of simulated time 0 (ROS time 0 means "no clock yet").
constexpr double kEpochS = 1.0;

std::optional<mission::Ending> EndingFromName(const std::string& name) {
  for (mission::Ending e : {mission::Ending::kArrived, mission::Ending::kCollision, mission::Ending::kBudgetExhausted,
                            mission::Ending::kNothingToExplore, mission::Ending::kTimeLimit, mission::Ending::kMapFailure}) {
    if (name == mission::EndingName(e)) return e;
  }
  return std::nullopt;
}

msg::TransformStamped Transform(const std::string& parent, const std::string& child, const Iso3d& X,
                                const ::ros::Time& stamp) {
  msg::TransformStamped t = TransformFromIsometry(parent, child, X);
  t.header.stamp = stamp;
  return t;
}

int Run() {
  ::ros::NodeHandle nh, pnh("~");
  std::string suite_name, suite_seed_text, episode_id, method_name, config_file, result_file;
  int run = 0;
  double rate = 1.0;
  pnh.param<std::string>("suite", suite_name, "quick");
  // ~suite_seed: "" = the suite's own seed, else another draw of the suite (as `airhunt run
  // --suite-seed`); a decimal string, as seeds are 64-bit (an int of a launch file without
  // type="str" is taken as its digits, anything else is an error below, never ignored).
  if (XmlRpc::XmlRpcValue value; pnh.getParam("suite_seed", value)) {
    if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
      suite_seed_text = static_cast<std::string>(value);
    } else if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      suite_seed_text = std::to_string(static_cast<int>(value));
    } else {
      suite_seed_text = value.toXml();
    }
  }
  pnh.param<std::string>("episode", episode_id, "neighborhood-01");
  pnh.param<std::string>("method", method_name, "airhunt");
  pnh.param<std::string>("config", config_file, "");
  pnh.param<std::string>("result_file", result_file, "");
  pnh.param("run", run, 0);
  pnh.param("rate", rate, 1.0);  // simulated seconds per wall second
  harness::EpisodeConfig config;
  if (!config_file.empty()) {
    Result<harness::EpisodeConfig> loaded = harness::LoadEpisodeConfig(config_file);
    if (!loaded.ok()) {
      ROS_FATAL("airhunt_sim_bridge: %s", loaded.status().ToString().c_str());
      return 2;
    }
    config = std::move(*loaded);
  }
  harness::EpisodeSpec spec;
  Result<mission::Method> method = mission::ParseMethod(method_name);
  if (!method.ok()) {
    ROS_FATAL("airhunt_sim_bridge: ~method: %s", method.status().ToString().c_str());
    return 2;
  }
  spec.method = *method;
  Result<std::optional<std::uint64_t>> suite_seed = ParseSeedParam("~suite_seed", suite_seed_text);
  if (!suite_seed.ok()) {
    ROS_FATAL("airhunt_sim_bridge: %s", suite_seed.status().ToString().c_str());
    return 2;
  }
  if (Status s = bench::SpecFromSuite(suite_name, *suite_seed, episode_id, method_name, run, &spec, &config); !s.ok()) {
    ROS_FATAL("airhunt_sim_bridge: %s", s.ToString().c_str());
    return 2;
  }
  // ~time_limit_s (> 0) replaces the suite's limit: the ctest keeps its runtime bounded.
  double time_limit_s = 0.0;
  pnh.param("time_limit_s", time_limit_s, 0.0);
  if (time_limit_s > 0.0) config.mission.sim_time_limit_s = time_limit_s;
  config.world.family = spec.family;
  config.world.seed = spec.world_seed;
  Result<harness::PreparedEpisode> prepared = harness::PrepareEpisode(spec, config);
  if (!prepared.ok()) {
    ROS_FATAL("airhunt_sim_bridge: %s", prepared.status().ToString().c_str());
    return 1;
  }
  harness::PreparedEpisode& ep = *prepared;
  // What the node needs to run the simulated VLM on the same world (read when it starts).
  nh.setParam("sim/world_family", spec.family);
  // Seeds as decimal strings: an XML-RPC int has 32 bits.
  nh.setParam("sim/world_seed", std::to_string(spec.world_seed));
  nh.setParam("sim/world_size_m", config.world.size_m);
  nh.setParam("sim/run_seed", std::to_string(spec.run_seed));
  nh.setParam("sim/time_limit_s", config.mission.sim_time_limit_s);
  nh.setParam("sim/max_vlm_queries", config.mission.max_vlm_queries);

  ::ros::Publisher pub_clock = nh.advertise<msg::Clock>("/clock", 10);
  ::ros::Publisher pub_odom = nh.advertise<msg::Odometry>("odometry", 50);
  ::ros::Publisher pub_cloud = nh.advertise<msg::PointCloud2>("lidar/points", 5);
  ::ros::Publisher pub_instruction = nh.advertise<msg::String>("instruction", 1, /*latch=*/true);
  ::ros::Publisher pub_detections = nh.advertise<msg::String>("detections", 20);
  ::ros::Publisher pub_tf = nh.advertise<msg::TFMessage>("/tf", 50);
  ::ros::Publisher pub_tf_static = nh.advertise<msg::TFMessage>("/tf_static", 1, /*latch=*/true);
  const auto rig = sim::ThreeCameraRig(config.sim.camera);
  struct CameraPubs {
    ::ros::Publisher image, depth, info, labels;
  };
  std::vector<CameraPubs> camera_pubs;
  for (const sim::CameraMount& m : rig) {
    const std::string base = "camera/" + m.name + "/";
    camera_pubs.push_back({nh.advertise<msg::Image>(base + "image", 5),
                           nh.advertise<msg::Image>(base + "depth", 5),
                           nh.advertise<msg::CameraInfo>(base + "camera_info", 5),
                           nh.advertise<msg::Image>(base + "labels", 5)});
  }

  std::optional<mission::FlightSetpoint> setpoint;
  int bad_setpoints = 0;
  ::ros::Subscriber sub_setpoint = nh.subscribe<msg::MultiDOFJointTrajectory>(
      "setpoint", 10, [&](const msg::MultiDOFJointTrajectory::ConstPtr& msg) {
        Result<mission::FlightSetpoint> s = SetpointFromTrajectory(*msg);
        if (!s.ok()) {
          ++bad_setpoints;
          ROS_WARN_THROTTLE(2.0, "airhunt_sim_bridge: rejected a message on setpoint: %s", s.status().message().c_str());
          return;
        }
        setpoint = *s;
      });
  nlohmann::json state;
  bool node_up = false;
  ::ros::Subscriber sub_state = nh.subscribe<msg::String>("mission_state", 10, [&](const msg::String::ConstPtr& m) {
    nlohmann::json j = nlohmann::json::parse(m->data, nullptr, false);
    if (j.is_discarded()) return;
    state = std::move(j);
    node_up = true;
  });
  std::vector<std::string> categories;
  ::ros::Subscriber sub_categories = nh.subscribe<msg::String>(
      "detector/categories", 1, [&](const msg::String::ConstPtr& m) {
        nlohmann::json j = nlohmann::json::parse(m->data, nullptr, false);
        if (j.is_discarded() || !j.contains("categories") || !j["categories"].is_array()) return;
        categories.clear();
        for (const auto& c : j["categories"]) {
          if (c.is_string()) categories.push_back(c.get<std::string>());
        }
      });

  // Wait for the node (its latched mission state) before the clock starts.
  const ::ros::WallTime wait_start = ::ros::WallTime::now();
  msg::Clock clock_msg;
  clock_msg.clock = ::ros::Time(kEpochS);
  while (::ros::ok() && !node_up) {
    pub_clock.publish(clock_msg);
    ::ros::spinOnce();
    ::ros::WallDuration(0.05).sleep();
    if ((::ros::WallTime::now() - wait_start).toSec() > 60.0) {
      ROS_FATAL("airhunt_sim_bridge: no mission_state from the node within 60 s");
      return 1;
    }
  }
  {
    msg::TFMessage statics;
    for (const sim::CameraMount& m : rig) {
      statics.transforms.push_back(Transform(kBaseFrame, m.name + "_optical",
                                             CameraPoseFromBody(PoseYaw{Vec3d::Zero(), 0.0}, m.yaw_offset_rad, m.p_BC),
                                             ::ros::Time(kEpochS)));
    }
    pub_tf_static.publish(statics);
  }
  msg::String instruction;
  instruction.data = ep.instruction;
  pub_instruction.publish(instruction);
  const std::string suite_label =
      suite_name + (suite_seed->has_value() ? " (suite seed " + std::to_string(**suite_seed) + ")" : "");
  ROS_INFO("airhunt_sim_bridge: %s %s: '%s', start (%.1f, %.1f, %.1f), rate %.1fx", suite_label.c_str(),
           episode_id.c_str(), ep.instruction.c_str(), ep.start_W.p_W.x(), ep.start_W.p_W.y(), ep.start_W.p_W.z(), rate);

  sim::SimulatedDetector sim_detector(*ep.scene, config.detector, RngStreams(spec.run_seed).Stream("detector").Next());
  harness::GroundTruthDetector detector(&sim_detector, nullptr);
  const sim::DroneOptions& drone_options = config.sim.drone;
  sim::DroneState drone;
  drone.p_W = ep.start_W.p_W;
  drone.yaw_rad = ep.start_W.yaw_rad;
  std::vector<Vec3d> flown_W{drone.p_W};
  harness::EpisodeResult result = ep.result;
  const double dt = 1.0 / drone_options.rate_hz;
  const double lidar_period = 1.0 / config.sim.lidar.rate_hz, camera_period = 1.0 / config.sim.camera.rate_hz;
  double next_lidar = 0.0, next_camera = 0.05, next_sample = 0.0;
  std::uint64_t lidar_index = 0;
  Rng lidar_noise = RngStreams(spec.run_seed).Stream("lidar_noise");  // sim.lidar.range_noise_m (unused at 0)
  std::optional<mission::Ending> ending;
  double mission_t_end = 0.0;
  bool collided = false;
  const double hard_limit_s = config.mission.sim_time_limit_s + 30.0;
  const ::ros::WallTime wall_start = ::ros::WallTime::now();
  double t = 0.0;
  int step = 0;
  while (::ros::ok() && !ending) {
    ++step;
    t = step * dt;
    const ::ros::Time stamp(kEpochS + t);
    clock_msg.clock = stamp;
    pub_clock.publish(clock_msg);
    const mission::FlightSetpoint sp = setpoint.value_or(mission::FlightSetpoint::Hold(ep.start_W));
    const Vec3d p_before = drone.p_W;
    drone = sim::StepDrone(drone, sim::DroneReference{sp.p_W, sp.v_W, sp.a_W, sp.yaw_rad}, drone_options);
    drone.t_s = t;
    if ((drone.p_W - p_before).squaredNorm() > 0.0) flown_W.push_back(drone.p_W);
    const mission::VehicleState vs{t, drone.p_W, drone.v_W, drone.a_W, drone.yaw_rad};
    pub_odom.publish(OdometryFromVehicleState(vs, stamp));
    {
      msg::TFMessage tf;
      Iso3d X_WB = Iso3d::Identity();
      X_WB.linear() = Eigen::AngleAxisd(drone.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
      X_WB.translation() = drone.p_W;
      tf.transforms.push_back(Transform(kMapFrame, kBaseFrame, X_WB, stamp));
      pub_tf.publish(tf);
    }
    if (t >= next_sample) {
      next_sample += config.mission.trajectory_sample_s;
      result.trajectory.push_back({t, drone.Pose(), drone.v_W.norm()});
    }
    if (const sim::CollisionResult hit = sim::CheckSphere(*ep.caster, drone.p_W, drone_options.radius_m, 0.0);
        hit.collided && !collided) {
      collided = true;
      ending = mission::Ending::kCollision;
      mission_t_end = state.value("t_s", t);
      break;
    }
    if (t >= next_lidar) {
      next_lidar += lidar_period;
      // No-return rays as a point beyond the range: the node's map carves free space along them.
      const map::Scan scan =
          harness::SimulateLidarScan(*ep.caster, config.sim.lidar, drone.p_W, drone.yaw_rad, lidar_index++,
                                     &lidar_noise);
      pub_cloud.publish(PointCloud2FromScan(scan, stamp));
    }
    if (t >= next_camera) {
      next_camera += camera_period;
      const auto images = sim::RenderRig(*ep.caster, drone.Pose(), rig, t);
      for (std::size_t c = 0; c < images.size(); ++c) {
        const perception::CameraFrame frame = sim::ToCameraFrame(images[c]);
        CameraMessages m = MessagesFromCameraFrame(frame, images[c].name + "_optical", stamp);
        camera_pubs[c].image.publish(m.rgb);
        camera_pubs[c].depth.publish(m.depth);
        camera_pubs[c].info.publish(m.info);
        if (m.labels) camera_pubs[c].labels.publish(*m.labels);
        DetectionsMessage d;
        d.camera = images[c].name;
        d.stamp_s = stamp.toSec();
        if (!categories.empty()) {
          Result<std::vector<perception::Detection>> found = detector.Detect(frame, categories);
          if (found.ok()) d.detections = std::move(*found);
        }
        msg::String msg;
        msg.data = DetectionsToJson(d);
        pub_detections.publish(msg);
      }
    }
    ::ros::spinOnce();
    if (state.contains("ending") && state["ending"].is_string()) {
      ending = EndingFromName(state["ending"].get<std::string>());
      mission_t_end = state.value("t_s", t);
      if (!ending) ending = mission::Ending::kTimeLimit;
    }
    if (t > hard_limit_s) {
      ending = mission::Ending::kTimeLimit;
      mission_t_end = state.value("t_s", t);
    }
    // Pace: simulated time runs at `rate` times the wall clock.
    const double ahead_s = t / rate - (::ros::WallTime::now() - wall_start).toSec();
    if (ahead_s > 0.0) ::ros::WallDuration(ahead_s).sleep();
  }
  if (!ending) return 1;  // shut down from outside
  result.flight_time_s = mission_t_end;
  result.sim_time_s = t;
  result.vlm_queries = state.value("vlm_queries", 0);
  if (state.contains("verified") && state["verified"].is_object()) {
    const std::uint64_t detection_id = state["verified"].value("detection_id", std::uint64_t{0});
    if (const std::uint32_t instance = detector.InstanceOf(detection_id); instance != 0) result.verified_object_id = instance;
  }
  if (Status s = harness::ScoreEpisode(*ep.target, std::move(flown_W), *ending, config.mission.success_radius_m, &result);
      !s.ok()) {
    ROS_FATAL("airhunt_sim_bridge: %s", s.ToString().c_str());
    return 1;
  }
  result.sim_speed = rate;
  result.wall_time_s = (::ros::WallTime::now() - wall_start).toSec();
  result.message = std::string("over ROS: ended by ") + mission::EndingName(*ending) + " at mission t = " +
                   std::to_string(mission_t_end) + " s; " + harness::FailureReasonName(result.failure) +
                   "; rejected setpoints " + std::to_string(bad_setpoints);
  const std::string text = harness::ToJson(result).dump();
  std::cout << text << std::endl;
  if (!result_file.empty()) {
    std::ofstream out(result_file);
    out << text << "\n";
    if (!out.good()) {
      ROS_ERROR("airhunt_sim_bridge: cannot write ~result_file '%s'", result_file.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace
}  // namespace airhunt::ros1

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "airhunt_sim_bridge");
  const int code = airhunt::ros1::Run();
  ::ros::shutdown();
  return code;
}
