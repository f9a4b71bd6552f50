#include "io/labels.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "model/pinyin.h"

namespace dvm::io {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void Malformed(const std::string& source, int line, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
}

// Praat text files, long or short form, carry the same sequence of values; the long form
// only adds "key =" labels. Like Praat's own reader, take the values and skip the labels.
struct Token {
  enum Kind { kNumber, kString, kFlag } kind;
  std::string text;
  double number = 0.0;
  int line = 0;
};

std::vector<Token> TokenizePraat(const std::string& text, const std::string& source) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  const size_t n = text.size();
  if (n >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // UTF-8 byte-order mark
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '"') {
      const int start_line = line;
      std::string value;
      ++i;
      bool closed = false;
      while (i < n) {
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            value += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        if (text[i] == '\n') ++line;
        value += text[i++];
      }
      if (!closed) Malformed(source, start_line, "unterminated string");
      tokens.push_back({Token::kString, value, 0.0, start_line});
    } else if (c == '<') {
      const size_t end = text.find('>', i);
      if (end == std::string::npos) Malformed(source, line, "unterminated <flag>");
      tokens.push_back({Token::kFlag, text.substr(i + 1, end - i - 1), 0.0, line});
      i = end + 1;
    } else if (c == '!') {
      while (i < n && text[i] != '\n') ++i;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      size_t end = i;
      while (end < n && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
      const std::string word = text.substr(i, end - i);
      double value = 0.0;
      const char* first = word.data() + (word[0] == '+' ? 1 : 0);
      auto [ptr, ec] = std::from_chars(first, word.data() + word.size(), value);
      if (ec != std::errc() || ptr != word.data() + word.size() || !std::isfinite(value)) {
        Malformed(source, line, "'" + word + "' is not a number");
      }
      tokens.push_back({Token::kNumber, word, value, line});
      i = end;
    } else {
      while (i < n && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;  // a label
    }
  }
  return tokens;
}

class TokenReader {
 public:
  TokenReader(std::vector<Token> tokens, std::string source)
      : tokens_(std::move(tokens)), source_(std::move(source)) {}
  const Token& Next(Token::Kind kind, const char* what) {
    if (i_ >= tokens_.size()) {
      Malformed(source_, tokens_.empty() ? 1 : tokens_.back().line,
                std::string("file ends where ") + what + " was expected");
    }
    const Token& t = tokens_[i_++];
    if (t.kind != kind) Malformed(source_, t.line, std::string("expected ") + what);
    return t;
  }
  double Number(const char* what) { return Next(Token::kNumber, what).number; }
  std::string String(const char* what) { return Next(Token::kString, what).text; }
  int Line() const { return i_ < tokens_.size() ? tokens_[i_].line : tokens_.back().line; }
  bool AtFlag() const { return i_ < tokens_.size() && tokens_[i_].kind == Token::kFlag; }
  void Skip() { ++i_; }

 private:
  std::vector<Token> tokens_;
  std::string source_;
  size_t i_ = 0;
};

long CountValue(TokenReader& in, const std::string& source, const char* what) {
  const int line = in.Line();
  const double count = in.Number(what);
  if (count < 0 || count != std::floor(count) || count > 1e8) {
    Malformed(source, line, std::string(what) + " must be a whole number");
  }
  return static_cast<long>(count);
}

std::string FormatSeconds(double ms) { return FormatNumber(ms / 1000.0); }

std::string QuotePraat(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

struct Interval {
  double start_ms, end_ms;
  std::string text;
};

// Fills gaps so the tier covers [xmin, xmax] without holes, as Praat requires.
std::vector<Interval> CoverTier(std::vector<Interval> items, double xmin_ms, double xmax_ms,
                                const std::string& filler) {
  std::vector<Interval> out;
  double t = xmin_ms;
  for (Interval& item : items) {
    if (item.start_ms > t + model::kTouchToleranceMs) out.push_back({t, item.start_ms, filler});
    item.start_ms = std::max(item.start_ms, t);
    if (item.end_ms > item.start_ms) out.push_back(item);
    t = std::max(t, item.end_ms);
  }
  if (xmax_ms > t + model::kTouchToleranceMs) out.push_back({t, xmax_ms, filler});
  if (out.empty()) out.push_back({xmin_ms, xmax_ms, filler});
  return out;
}

void AppendTier(std::ostringstream& out, int index, const std::string& name,
                const std::vector<Interval>& intervals, double xmin_ms, double xmax_ms) {
  out << "    item [" << index << "]:\n"
      << "        class = \"IntervalTier\"\n"
      << "        name = " << QuotePraat(name) << "\n"
      << "        xmin = " << FormatSeconds(xmin_ms) << "\n"
      << "        xmax = " << FormatSeconds(xmax_ms) << "\n"
      << "        intervals: size = " << intervals.size() << "\n";
  for (size_t i = 0; i < intervals.size(); ++i) {
    out << "        intervals [" << i + 1 << "]:\n"
        << "            xmin = " << FormatSeconds(intervals[i].start_ms) << "\n"
        << "            xmax = " << FormatSeconds(intervals[i].end_ms) << "\n"
        << "            text = " << QuotePraat(intervals[i].text) << "\n";
  }
}

}  // namespace

LabelFormat LabelFormatForPath(const std::string& path) {
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".textgrid")) return LabelFormat::kTextGrid;
  if (EndsWith(lower, ".txt") || EndsWith(lower, ".tsv")) return LabelFormat::kAudacity;
  throw std::invalid_argument("'" + path +
                              "': unknown label format (use .TextGrid, or .txt/.tsv for "
                              "Audacity labels)");
}

model::Timeline ParseTextGrid(const std::string& text, const std::string& source) {
  TokenReader in(TokenizePraat(text, source), source);
  if (in.String("File type") != "ooTextFile") Malformed(source, 1, "not a Praat text file");
  if (in.String("Object class").rfind("TextGrid", 0) != 0) Malformed(source, 2, "not a TextGrid");
  in.Number("xmin");
  in.Number("xmax");
  if (!in.AtFlag()) Malformed(source, in.Line(), "expected tiers? <exists>");
  in.Skip();
  const long tiers = CountValue(in, source, "tier count");

  model::Timeline timeline;
  bool found = false;
  for (long t = 0; t < tiers; ++t) {
    const std::string klass = in.String("tier class");
    const int name_line = in.Line();
    const std::string name = in.String("tier name");
    in.Number("tier xmin");
    in.Number("tier xmax");
    const long count = CountValue(in, source, "interval count");
    if (klass == "TextTier") {
      for (long k = 0; k < count; ++k) {
        in.Number("point time");
        in.String("point mark");
      }
      continue;
    }
    if (klass != "IntervalTier") Malformed(source, name_line, "unknown tier class '" + klass + "'");
    const bool phones = name == "phones";
    const bool syllables = name == "syllables";
    found = found || phones || syllables;
    double previous_end_ms = -INFINITY;
    for (long k = 0; k < count; ++k) {
      const int line = in.Line();
      const double start_ms = in.Number("interval xmin") * 1000.0;
      const double end_ms = in.Number("interval xmax") * 1000.0;
      const std::string label = Trim(in.String("interval text"));
      if (end_ms < start_ms) Malformed(source, line, "interval ends before it starts");
      if (start_ms < previous_end_ms - model::kTouchToleranceMs) {
        Malformed(source, line, "interval overlaps the one before it in tier '" + name + "'");
      }
      previous_end_ms = end_ms;
      if (phones) {
        timeline.phones.push_back({start_ms, end_ms, label.empty() ? model::kSilence : label});
      } else if (syllables && !label.empty() && label != model::kSilence) {
        timeline.syllables.push_back({start_ms, end_ms, label});
      }
    }
  }
  if (!found) Malformed(source, 1, "no interval tier named 'phones' or 'syllables'");
  return timeline;
}

std::string FormatTextGrid(const model::Timeline& timeline) {
  const double xmin_ms = std::min(0.0, model::TimelineStartMs(timeline));
  const double xmax_ms = std::max(model::TimelineEndMs(timeline), xmin_ms);
  std::vector<Interval> syllables;
  for (const auto& s : timeline.syllables) syllables.push_back({s.start_ms, s.end_ms, s.pinyin});
  std::vector<Interval> phones;
  for (const auto& p : timeline.phones) {
    phones.push_back({p.start_ms, p.end_ms, model::IsSilence(p.viseme) ? model::kSilence : p.viseme});
  }
  std::ostringstream out;
  out << "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n"
      << "xmin = " << FormatSeconds(xmin_ms) << "\nxmax = " << FormatSeconds(xmax_ms) << "\n"
      << "tiers? <exists>\nsize = 2\nitem []:\n";
  AppendTier(out, 1, "syllables", CoverTier(syllables, xmin_ms, xmax_ms, ""), xmin_ms, xmax_ms);
  AppendTier(out, 2, "phones", CoverTier(phones, xmin_ms, xmax_ms, model::kSilence), xmin_ms, xmax_ms);
  return out.str();
}

model::Timeline ParseAudacityLabels(const std::string& text, const std::string& source) {
  model::Timeline timeline;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || line[0] == '\\') continue;  // blank, or spectral-selection line
    std::vector<std::string> fields;
    std::string field;
    std::istringstream cells(line);
    while (std::getline(cells, field, '\t')) fields.push_back(field);
    if (fields.size() < 2) Malformed(source, number, "expected start<TAB>end<TAB>label");
    double seconds[2];
    for (int k = 0; k < 2; ++k) {
      const std::string cell = Trim(fields[k]);
      auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), seconds[k]);
      if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size() ||
          !std::isfinite(seconds[k])) {
        Malformed(source, number, "'" + cell + "' is not a time in seconds");
      }
    }
    if (seconds[1] < seconds[0]) Malformed(source, number, "label ends before it starts");
    if (seconds[1] == seconds[0]) Malformed(source, number, "point labels are not supported");
    const std::string label = fields.size() > 2 ? Trim(fields[2]) : "";
    const double start_ms = seconds[0] * 1000.0;
    const double end_ms = seconds[1] * 1000.0;
    if (label.empty() || model::IsKnownViseme(label)) {
      timeline.phones.push_back({start_ms, end_ms, label.empty() ? model::kSilence : label});
    } else {
      timeline.syllables.push_back({start_ms, end_ms, label});
    }
  }
  auto by_start = [](const auto& a, const auto& b) { return a.start_ms < b.start_ms; };
  std::stable_sort(timeline.phones.begin(), timeline.phones.end(), by_start);
  std::stable_sort(timeline.syllables.begin(), timeline.syllables.end(), by_start);
  for (size_t i = 1; i < timeline.phones.size(); ++i) {
    if (timeline.phones[i].start_ms < timeline.phones[i - 1].end_ms - model::kTouchToleranceMs) {
      throw std::invalid_argument(source + ": phone labels at " +
                                  FormatSeconds(timeline.phones[i].start_ms) + " s overlap");
    }
  }
  if (timeline.phones.empty() && timeline.syllables.empty()) {
    throw std::invalid_argument(source + ": no labels");
  }
  return timeline;
}

std::string FormatAudacityLabels(const model::Timeline& timeline) {
  std::ostringstream out;
  for (const auto& p : timeline.phones) {
    out << FormatSeconds(p.start_ms) << '\t' << FormatSeconds(p.end_ms) << '\t'
        << (model::IsSilence(p.viseme) ? model::kSilence : p.viseme) << '\n';
  }
  return out.str() + FormatAudacitySyllables(timeline);
}

std::string FormatAudacitySyllables(const model::Timeline& timeline) {
  std::ostringstream out;
  for (const auto& s : timeline.syllables) {
    out << FormatSeconds(s.start_ms) << '\t' << FormatSeconds(s.end_ms) << '\t' << s.pinyin << '\n';
  }
  return out.str();
}

model::Timeline ReadLabels(const std::string& path) {
  const LabelFormat format = LabelFormatForPath(path);
  const std::string text = ReadFile(path);
  return format == LabelFormat::kTextGrid ? ParseTextGrid(text, path)
                                          : ParseAudacityLabels(text, path);
}

void WriteLabels(const std::string& path, const model::Timeline& timeline) {
  const LabelFormat format = LabelFormatForPath(path);
  WriteFileAtomically(path, format == LabelFormat::kTextGrid ? FormatTextGrid(timeline)
                                                             : FormatAudacityLabels(timeline));
}

}  // namespace dvm::io
