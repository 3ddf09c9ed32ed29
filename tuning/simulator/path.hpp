// Reference paths made of lines and arcs, traversed at constant speed so the reference is a
// function of time; and the scenario files (YAML) that describe them.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace flcgen {

struct PathSample {
  Eigen::Vector2d position;
  double heading_rad;
  double curvature_per_m;  // signed: positive turns left (counterclockwise)
};

// One piece of constant curvature: a line (curvature 0) or an arc.
struct PathSegment {
  enum class Kind { kLine, kArc };
  Kind kind;
  Eigen::Vector2d start;
  double start_heading_rad;
  double length_m;
  double curvature_per_m;
  double start_distance_m;  // arc length from the path's start to this segment's start
  int source_line;          // in the scenario file, for messages

  PathSample at(double distance_along_segment_m) const;
};

class ReferencePath {
 public:
  ReferencePath() = default;
  explicit ReferencePath(std::vector<PathSegment> segments);

  double length_m() const { return length_m_; }
  const std::vector<PathSegment>& segments() const { return segments_; }
  // The point at arc length s. Before the start and past the end the path continues straight
  // along its first and last headings, so a look-ahead point is always defined.
  PathSample sample(double s) const;

  // Walks the path forward with amortised O(1) segment lookup; s must not decrease between calls.
  class Cursor {
   public:
    explicit Cursor(const ReferencePath& path) : path_(&path) {}
    PathSample sample(double s);

   private:
    const ReferencePath* path_;
    size_t segment_ = 0;
  };

 private:
  PathSample sample_in(size_t segment, double s) const;
  PathSample segment_at(size_t segment, double u) const;  // PathSegment::at with cached trig

  std::vector<PathSegment> segments_;
  // cos and sin of each segment's start heading, computed once: the simulator samples the path
  // twice per control period.
  std::vector<Eigen::Vector2d> start_direction_;
  double length_m_ = 0.0;
};

// A list of segments starting from a pose. A line may set its own absolute heading: where that
// differs from the path's heading so far, the path has a corner (a heading jump) there.
struct Scenario {
  std::string source_path;
  std::string name;
  std::string description;
  ReferencePath path;
};

// A scenario file holds at most this many segments: the YAML of one costs about a kilobyte in the
// parser, and a path that long is several scenarios (the run's cost is bounded by --max-steps).
inline constexpr long kMaxScenarioSegments = 100'000;

Scenario load_scenario(const std::string& path);
// The same for a scenario already in memory; `path` names it in messages.
Scenario load_scenario_text(const std::string& text, const std::string& path);

}  // namespace flcgen
