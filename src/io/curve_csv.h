#pragma once
// Curve and track CSV files (SPEC §3).
//
// Curves (from a model, MW0 units):  time_ms,width,opening,upper,lower
// Tracks (from the tracker, px):     frame,time_ms,<params…>,confidence,status
//   (column order is free on reading; `frame`, `confidence` and `status` mark a track;
//   status is `ok` or `lost`; extra numeric columns such as centre_x_px are kept)
//
//   dvm::io::WriteCurves("out.csv", curves);                 // atomic, 9+ digits
//   dvm::io::Track track = dvm::io::ReadTrack("track.csv");

#include <string>
#include <vector>

#include "model/synthesis.h"

namespace dvm::io {

void WriteCurves(const std::string& path, const model::Curves& curves);
std::string FormatCurves(const model::Curves& curves);
model::Curves ReadCurves(const std::string& path);
model::Curves ParseCurves(const std::string& text, const std::string& source_name);

struct TrackFrame {
  long frame = 0;
  double time_ms = 0.0;
  std::vector<double> values;  // by Track::parameters
  double confidence = 1.0;
  bool ok = true;              // status: ok / lost
  std::vector<double> extra;   // by Track::extra_columns
};

struct Track {
  std::vector<std::string> parameters;     // mouth parameters, px
  std::vector<std::string> extra_columns;  // other numeric columns, kept in order
  std::vector<TrackFrame> frames;
};

Track ReadTrack(const std::string& path);
Track ParseTrack(const std::string& text, const std::string& source_name);
std::string FormatTrack(const Track& track);
void WriteTrack(const std::string& path, const Track& track);

// Shortest text that reads back to the same double ("%.17g" trimmed); never less than
// 9 significant digits of precision.
std::string FormatNumber(double value);

}  // namespace dvm::io
