#include "simulator/path.hpp"

#include <cmath>

#include "common/number_format.hpp"
#include "common/yaml_reader.hpp"

namespace flcgen {

PathSample PathSegment::at(double u) const {
  if (kind == Kind::kLine) {
    const Eigen::Vector2d direction(std::cos(start_heading_rad), std::sin(start_heading_rad));
    return {start + u * direction, start_heading_rad, 0.0};
  }
  const double heading = start_heading_rad + curvature_per_m * u;
  const Eigen::Vector2d offset(std::sin(heading) - std::sin(start_heading_rad),
                               std::cos(start_heading_rad) - std::cos(heading));
  return {start + offset / curvature_per_m, heading, curvature_per_m};
}

ReferencePath::ReferencePath(std::vector<PathSegment> segments) : segments_(std::move(segments)) {
  for (const PathSegment& segment : segments_) {
    length_m_ += segment.length_m;
    start_direction_.emplace_back(std::cos(segment.start_heading_rad), std::sin(segment.start_heading_rad));
  }
}

// The same formulas as PathSegment::at, bit for bit, without recomputing the start's cos and sin.
PathSample ReferencePath::segment_at(size_t index, double u) const {
  const PathSegment& segment = segments_[index];
  const Eigen::Vector2d& direction = start_direction_[index];
  if (segment.kind == PathSegment::Kind::kLine) return {segment.start + u * direction, segment.start_heading_rad, 0.0};
  const double heading = segment.start_heading_rad + segment.curvature_per_m * u;
  const Eigen::Vector2d offset(std::sin(heading) - direction.y(), direction.x() - std::cos(heading));
  return {segment.start + offset / segment.curvature_per_m, heading, segment.curvature_per_m};
}

PathSample ReferencePath::sample_in(size_t index, double s) const {
  const PathSegment& segment = segments_[index];
  const double u = s - segment.start_distance_m;
  if (u > segment.length_m && index + 1 == segments_.size()) {
    PathSample end = segment_at(index, segment.length_m);
    end.position += (u - segment.length_m) * Eigen::Vector2d(std::cos(end.heading_rad), std::sin(end.heading_rad));
    end.curvature_per_m = 0.0;
    return end;
  }
  if (u < 0.0) {  // only before the first segment
    PathSample start = segment_at(index, 0.0);
    start.position += u * Eigen::Vector2d(std::cos(start.heading_rad), std::sin(start.heading_rad));
    start.curvature_per_m = 0.0;
    return start;
  }
  return segment_at(index, u);
}

PathSample ReferencePath::sample(double s) const {
  size_t index = 0;
  while (index + 1 < segments_.size() && s >= segments_[index + 1].start_distance_m) ++index;
  return sample_in(index, s);
}

PathSample ReferencePath::Cursor::sample(double s) {
  const auto& segments = path_->segments_;
  while (segment_ + 1 < segments.size() && s >= segments[segment_ + 1].start_distance_m) ++segment_;
  return path_->sample_in(segment_, s);
}

namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

double positive_number(const MapReader& reader, const char* key) {
  const YamlValue value = reader.required(key);
  const double number = value.as_number();
  if (!(number > 0.0)) value.fail("expected a positive number, got " + format_number(number));
  return number;
}

}  // namespace

namespace {

Scenario scenario_from_document(const YamlValue& root, const std::string& file) {
  const MapReader reader(root, {"name", "description", "start", "segments"});
  Scenario scenario;
  scenario.source_path = file;
  scenario.name = reader.required("name").as_identifier();
  if (auto description = reader.optional("description")) scenario.description = description->as_string();

  Eigen::Vector2d position(0.0, 0.0);
  double heading = 0.0;
  if (auto start = reader.optional("start")) {
    const MapReader start_reader(*start, {"x_m", "y_m", "heading_deg"});
    if (auto v = start_reader.optional("x_m")) position.x() = v->as_number();
    if (auto v = start_reader.optional("y_m")) position.y() = v->as_number();
    if (auto v = start_reader.optional("heading_deg")) heading = radians(v->as_number());
  }

  std::vector<PathSegment> segments;
  double distance = 0.0;
  const YamlValue list = reader.required("segments");
  if (list.is_sequence() && list.node().size() > static_cast<size_t>(kMaxScenarioSegments))
    list.fail(std::to_string(list.node().size()) + " segments, more than the limit of " +
              std::to_string(kMaxScenarioSegments) + " per scenario");
  for (const YamlValue& item : list.items()) {
    const MapReader kind_reader(item.renamed("segment"), {"line", "arc"});
    if (kind_reader.entries().size() != 1) item.fail("expected one of 'line' or 'arc' per segment");
    PathSegment segment{};
    segment.source_line = item.where().line;
    segment.start = position;
    segment.start_distance_m = distance;
    if (auto line = kind_reader.optional("line")) {
      const MapReader line_reader(*line, {"length_m", "heading_deg"});
      segment.kind = PathSegment::Kind::kLine;
      segment.length_m = positive_number(line_reader, "length_m");
      if (auto h = line_reader.optional("heading_deg")) heading = radians(h->as_number());
      segment.curvature_per_m = 0.0;
    } else {
      const YamlValue arc = *kind_reader.optional("arc");
      const MapReader arc_reader(arc, {"radius_m", "angle_deg"});
      segment.kind = PathSegment::Kind::kArc;
      const double radius = positive_number(arc_reader, "radius_m");
      const YamlValue angle_value = arc_reader.required("angle_deg");
      const double angle = radians(angle_value.as_number());
      if (angle == 0.0) angle_value.fail("expected a non-zero angle (positive turns left)");
      segment.length_m = radius * std::abs(angle);
      segment.curvature_per_m = (angle > 0 ? 1.0 : -1.0) / radius;
    }
    segment.start_heading_rad = heading;
    const PathSample end = segment.at(segment.length_m);
    position = end.position;
    heading = end.heading_rad;
    distance += segment.length_m;
    segments.push_back(segment);
  }
  if (segments.empty()) list.fail("expected at least one segment");
  scenario.path = ReferencePath(std::move(segments));
  return scenario;
}

}  // namespace

Scenario load_scenario(const std::string& path) { return scenario_from_document(YamlValue::load_file(path), path); }

Scenario load_scenario_text(const std::string& text, const std::string& path) {
  return scenario_from_document(YamlValue::load_text(text, path), path);
}

}  // namespace flcgen
