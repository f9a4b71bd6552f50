#include "io/curve_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"

namespace dvm::io {
namespace {

[[noreturn]] void Malformed(const std::string& source, size_t line, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> SplitCsvLine(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double ParseCell(const std::string& cell, const std::string& column, const std::string& source,
                 size_t line) {
  double value = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (cell.empty() || ec != std::errc() || ptr != last) {
    // from_chars does not take "nan"/"inf": a lost frame may carry nan values.
    if (cell == "nan" || cell == "NaN") return NAN;
    Malformed(source, line, "column '" + column + "': '" + cell + "' is not a number");
  }
  return value;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<size_t> row_lines;
};

Table ReadTable(const std::string& text, const std::string& source) {
  Table table;
  std::istringstream in(text);
  std::string line;
  size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    auto cells = SplitCsvLine(line);
    if (table.header.empty()) {
      table.header = cells;
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) Malformed(source, number, "empty column name");
        if (std::count(cells.begin(), cells.end(), cells[i]) > 1) {
          Malformed(source, number, "column '" + cells[i] + "' appears twice");
        }
      }
      continue;
    }
    if (cells.size() != table.header.size()) {
      Malformed(source, number, "expected " + std::to_string(table.header.size()) +
                                    " columns, found " + std::to_string(cells.size()));
    }
    table.rows.push_back(std::move(cells));
    table.row_lines.push_back(number);
  }
  if (table.header.empty()) throw std::invalid_argument(source + ": empty file, no header");
  return table;
}

std::string Join(const std::vector<std::string>& cells) {
  std::string out;
  for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
  return out + "\n";
}

}  // namespace

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[64];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (ec != std::errc()) throw std::logic_error("cannot format a number");
  return std::string(buffer, ptr);
}

std::string FormatCurves(const model::Curves& curves) {
  std::vector<std::string> header = {"time_ms"};
  header.insert(header.end(), curves.parameters.begin(), curves.parameters.end());
  std::string out = Join(header);
  for (size_t i = 0; i < curves.times_ms.size(); ++i) {
    out += FormatNumber(curves.times_ms[i]);
    for (const auto& values : curves.values) out += "," + FormatNumber(values[i]);
    out += "\n";
  }
  return out;
}

void WriteCurves(const std::string& path, const model::Curves& curves) {
  WriteFileAtomically(path, FormatCurves(curves));
}

model::Curves ParseCurves(const std::string& text, const std::string& source) {
  Table table = ReadTable(text, source);
  if (table.header[0] != "time_ms") Malformed(source, 1, "the first column must be time_ms");
  if (table.header.size() < 2) Malformed(source, 1, "no parameter columns");
  model::Curves curves;
  curves.parameters.assign(table.header.begin() + 1, table.header.end());
  curves.values.resize(curves.parameters.size());
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const double t = ParseCell(table.rows[r][0], "time_ms", source, table.row_lines[r]);
    if (!std::isfinite(t)) Malformed(source, table.row_lines[r], "time_ms must be finite");
    if (!curves.times_ms.empty() && t <= curves.times_ms.back()) {
      Malformed(source, table.row_lines[r], "time_ms must increase");
    }
    curves.times_ms.push_back(t);
    for (size_t p = 0; p < curves.parameters.size(); ++p) {
      curves.values[p].push_back(
          ParseCell(table.rows[r][p + 1], curves.parameters[p], source, table.row_lines[r]));
    }
  }
  return curves;
}

model::Curves ReadCurves(const std::string& path) { return ParseCurves(ReadFile(path), path); }

Track ParseTrack(const std::string& text, const std::string& source) {
  Table table = ReadTable(text, source);
  int frame_col = -1, time_col = -1, confidence_col = -1, status_col = -1;
  std::vector<int> param_cols, extra_cols;
  Track track;
  const auto& defaults = model::DefaultParameters();
  for (size_t c = 0; c < table.header.size(); ++c) {
    const std::string& name = table.header[c];
    const int col = static_cast<int>(c);
    if (name == "frame") frame_col = col;
    else if (name == "time_ms") time_col = col;
    else if (name == "confidence") confidence_col = col;
    else if (name == "status") status_col = col;
    else if (std::find(defaults.begin(), defaults.end(), name) != defaults.end()) {
      param_cols.push_back(col);
      track.parameters.push_back(name);
    } else {
      extra_cols.push_back(col);
      track.extra_columns.push_back(name);
    }
  }
  for (auto [col, name] : {std::pair{frame_col, "frame"}, std::pair{time_col, "time_ms"},
                           std::pair{confidence_col, "confidence"}, std::pair{status_col, "status"}}) {
    if (col < 0) Malformed(source, 1, std::string("missing column '") + name + "'");
  }
  if (param_cols.empty()) Malformed(source, 1, "no mouth-parameter columns (width, opening, upper, lower)");

  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    const size_t line = table.row_lines[r];
    TrackFrame f;
    const double frame = ParseCell(row[frame_col], "frame", source, line);
    if (!(frame >= 0) || frame != std::floor(frame)) Malformed(source, line, "frame must be a whole number");
    f.frame = static_cast<long>(frame);
    f.time_ms = ParseCell(row[time_col], "time_ms", source, line);
    if (!std::isfinite(f.time_ms)) Malformed(source, line, "time_ms must be finite");
    if (!track.frames.empty() && f.time_ms <= track.frames.back().time_ms) {
      Malformed(source, line, "time_ms must increase");
    }
    f.confidence = ParseCell(row[confidence_col], "confidence", source, line);
    if (!(f.confidence >= 0.0 && f.confidence <= 1.0)) Malformed(source, line, "confidence must lie in 0..1");
    const std::string& status = row[status_col];
    if (status != "ok" && status != "lost") {
      Malformed(source, line, "status must be 'ok' or 'lost', not '" + status + "'");
    }
    f.ok = status == "ok";
    for (int c : param_cols) {
      f.values.push_back(ParseCell(row[c], table.header[c], source, line));
      if (f.ok && !std::isfinite(f.values.back())) {
        Malformed(source, line, "column '" + table.header[c] + "' must be finite on an ok frame");
      }
    }
    for (int c : extra_cols) f.extra.push_back(ParseCell(row[c], table.header[c], source, line));
    track.frames.push_back(std::move(f));
  }
  return track;
}

Track ReadTrack(const std::string& path) { return ParseTrack(ReadFile(path), path); }

std::string FormatTrack(const Track& track) {
  std::vector<std::string> header = {"frame", "time_ms"};
  header.insert(header.end(), track.parameters.begin(), track.parameters.end());
  header.insert(header.end(), track.extra_columns.begin(), track.extra_columns.end());
  header.push_back("confidence");
  header.push_back("status");
  std::string out = Join(header);
  for (const TrackFrame& f : track.frames) {
    out += std::to_string(f.frame) + "," + FormatNumber(f.time_ms);
    for (double v : f.values) out += "," + FormatNumber(v);
    for (double v : f.extra) out += "," + FormatNumber(v);
    out += "," + FormatNumber(f.confidence) + "," + (f.ok ? "ok" : "lost") + "\n";
  }
  return out;
}

void WriteTrack(const std::string& path, const Track& track) {
  WriteFileAtomically(path, FormatTrack(track));
}

}  // namespace dvm::io
