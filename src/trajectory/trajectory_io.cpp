#include "parkbench/trajectory/trajectory_io.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "parkbench/io/atomic_file.hpp"

namespace parkbench::trajectory {

std::string trajectory_to_csv(const Trajectory& trajectory) {
  std::ostringstream out;
  out.precision(9);
  out << "t_s,x_m,y_m,yaw_rad,v_mps,a_mps2,steer_rad,gear\n";
  for (const TrajectoryPoint& p : trajectory.points)
    out << p.t_s << ',' << p.pose.x << ',' << p.pose.y << ',' << p.pose.heading_rad << ','
        << p.v_mps << ',' << p.a_mps2 << ',' << p.steer_rad << ',' << p.gear << '\n';
  return out.str();
}

std::string trajectory_to_json(const Trajectory& trajectory) {
  using nlohmann::json;
  json segments = json::array();
  for (const TrajectorySegment& s : trajectory.segments)
    segments.push_back({{"gear", s.path.direction},
                        {"outcome", to_string(s.path.outcome)},
                        {"length_m", s.path.length_m()},
                        {"start_s", s.start_s},
                        {"stop_s", s.stop_s},
                        {"cruise_mps", s.cruise_mps}});
  json points = json::array();
  for (const TrajectoryPoint& p : trajectory.points)
    points.push_back({{"t_s", p.t_s},
                      {"x_m", p.pose.x},
                      {"y_m", p.pose.y},
                      {"yaw_rad", p.pose.heading_rad},
                      {"v_mps", p.v_mps},
                      {"a_mps2", p.a_mps2},
                      {"steer_rad", p.steer_rad},
                      {"gear", p.gear}});
  const json j{{"duration_s", trajectory.duration_s()},
               {"segments", std::move(segments)},
               {"points", std::move(points)}};
  return j.dump(1) + "\n";
}

void save_trajectory_csv(const Trajectory& trajectory, const std::filesystem::path& file) {
  io::write_file_atomically(file, trajectory_to_csv(trajectory));
}

void save_trajectory_json(const Trajectory& trajectory, const std::filesystem::path& file) {
  io::write_file_atomically(file, trajectory_to_json(trajectory));
}

}  // namespace parkbench::trajectory
