#pragma once
// A small plotting surface for dvm's figures: stacked panels sharing one time axis, lines
// (solid, dashed, dotted), vertical marks with labels, written to PNG. OpenCV stays inside.
//
//   dvm::plot::Figure figure(1200, 700, "ba1 ma1");
//   auto& top = figure.AddPanel("dominance share", 1.0);
//   top.AddLine(times, share, dvm::plot::Colour::ForIndex(2), dvm::plot::Stroke::kSolid, "a");
//   figure.SetTimeRange(0, 1200);
//   figure.WritePng("out.png");   // atomic

#include <cstdint>
#include <string>
#include <vector>

namespace dvm::plot {

struct Colour {
  uint8_t r = 0, g = 0, b = 0;
  static Colour ForIndex(int index);  // a qualitative palette
};

enum class Stroke { kSolid, kDashed, kDotted, kDots };

struct Line {
  std::vector<double> x, y;  // x in ms; NaN y leaves a gap
  Colour colour;
  Stroke stroke = Stroke::kSolid;
  std::string label;         // drawn at the line's highest point when not empty
  double thickness = 1.5;
};

struct Mark {
  double x = 0.0;       // ms
  std::string label;    // drawn between this mark and the next one, under the axis
};

class Panel {
 public:
  explicit Panel(std::string title, double height_share)
      : title_(std::move(title)), height_share_(height_share) {}
  void AddLine(Line line) { lines_.push_back(std::move(line)); }
  void AddLine(std::vector<double> x, std::vector<double> y, Colour colour,
               Stroke stroke = Stroke::kSolid, std::string label = "");
  void SetYRange(double lo, double hi);  // default: fitted to the data
  void SetMarks(std::vector<Mark> marks) { marks_ = std::move(marks); }

 private:
  friend class Figure;
  std::string title_;
  double height_share_;
  std::vector<Line> lines_;
  std::vector<Mark> marks_;
  bool fixed_y_ = false;
  double y_lo_ = 0.0, y_hi_ = 1.0;
};

class Figure {
 public:
  Figure(int width_px, int height_px, std::string title);
  Panel& AddPanel(std::string title, double height_share = 1.0);
  void SetTimeRange(double start_ms, double end_ms);
  std::vector<uint8_t> EncodePng() const;
  void WritePng(const std::string& path) const;  // atomic; throws std::runtime_error

 private:
  int width_px_, height_px_;
  std::string title_;
  std::vector<Panel> panels_;
  double start_ms_ = 0.0, end_ms_ = 1.0;
  bool fixed_time_ = false;
};

}  // namespace dvm::plot
