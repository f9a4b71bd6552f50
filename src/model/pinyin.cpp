#include "model/pinyin.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "model/mandarin_finals.h"

namespace dvm::model {
namespace {

const std::unordered_set<std::string>& LegalSet() {
  static const std::unordered_set<std::string> kSet(mandarin::LegalSyllables().begin(),
                                                    mandarin::LegalSyllables().end());
  return kSet;
}

const std::map<std::string, const mandarin::FinalDecomposition*>& FinalIndex() {
  static const auto kIndex = [] {
    std::map<std::string, const mandarin::FinalDecomposition*> index;
    for (const auto& f : mandarin::FinalTable()) index[f.canonical] = &f;
    return index;
  }();
  return kIndex;
}

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

// Lower-case ASCII letters, ü (any spelling) as v.
std::string Normalise(const std::string& written) {
  std::string s = ReplaceAll(written, "\xC3\xBC", "v");  // ü
  s = ReplaceAll(s, "\xC3\x9C", "v");                    // Ü
  s = ReplaceAll(s, "u:", "v");
  s = ReplaceAll(s, "U:", "v");
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// The canonical (unabbreviated) final, with ü written "ü".
std::string CanonicalFinal(const std::string& initial, const std::string& syllable) {
  static const std::map<std::string, std::string> kZeroInitial = {
      {"yi", "i"},     {"ya", "ia"},     {"yo", "io"},    {"ye", "ie"},    {"yao", "iao"},
      {"you", "iou"},  {"yan", "ian"},   {"yin", "in"},   {"yang", "iang"}, {"ying", "ing"},
      {"yong", "iong"}, {"wu", "u"},     {"wa", "ua"},    {"wo", "uo"},    {"wai", "uai"},
      {"wei", "uei"},  {"wan", "uan"},   {"wen", "uen"},  {"wang", "uang"}, {"weng", "ueng"},
      {"yu", "v"},     {"yue", "ve"},    {"yuan", "van"}, {"yun", "vn"}};
  std::string f;
  if (initial.empty()) {
    auto it = kZeroInitial.find(syllable);
    f = it != kZeroInitial.end() ? it->second : syllable;
  } else {
    f = syllable.substr(initial.size());
    const bool palatal = initial == "j" || initial == "q" || initial == "x";
    const bool apical = initial == "zh" || initial == "ch" || initial == "sh" || initial == "r" ||
                        initial == "z" || initial == "c" || initial == "s";
    if (palatal && !f.empty() && f[0] == 'u') f[0] = 'v';
    if (f == "iu") f = "iou";
    if (f == "ui") f = "uei";
    if (f == "un") f = "uen";
    if (apical && f == "i") f = "-i";
  }
  return ReplaceAll(f, "v", "\xC3\xBC");
}

}  // namespace

const std::vector<std::string>& InitialVisemes() {
  static const std::vector<std::string> kInitials = {"b", "p", "m",  "f",  "d",  "t", "n", "l",
                                                     "g", "k", "h",  "j",  "q",  "x", "zh",
                                                     "ch", "sh", "r", "z", "c", "s"};
  return kInitials;
}

const std::vector<std::string>& FinalVisemes() {
  static const std::vector<std::string> kFinals = {"a", "o", "e", "i", "u", "v", "er", "ii"};
  return kFinals;
}

bool IsKnownViseme(const std::string& name) {
  if (name == kSilence) return true;
  const auto& i = InitialVisemes();
  const auto& f = FinalVisemes();
  return std::find(i.begin(), i.end(), name) != i.end() ||
         std::find(f.begin(), f.end(), name) != f.end();
}

PinyinSyllable ParsePinyin(const std::string& written) {
  PinyinSyllable out;
  out.written = written;
  std::string s = Normalise(written);
  const std::string quoted = "pinyin syllable '" + written + "'";
  if (s.empty()) throw std::invalid_argument("empty pinyin syllable");
  if (std::isdigit(static_cast<unsigned char>(s.back()))) {
    const int tone = s.back() - '0';
    if (tone < 1 || tone > 5) {
      throw std::invalid_argument(quoted + ": tone digit must be 1 to 5");
    }
    out.tone = tone;
    s.pop_back();
  }
  for (char ch : s) {
    if (ch < 'a' || ch > 'z') {
      throw std::invalid_argument(quoted + ": only letters, ü/v and one tone digit 1-5 are allowed");
    }
  }
  const auto& legal = LegalSet();
  if (legal.count(s) == 0) {
    if (s.size() > 2 && s.back() == 'r' && legal.count(s.substr(0, s.size() - 1)) != 0) {
      throw std::invalid_argument(quoted + ": erhua (r-coloured finals) is not supported; "
                                  "write the base syllable and er separately");
    }
    throw std::invalid_argument(quoted + " is not a syllable of standard Mandarin");
  }

  for (const char* initial : {"zh", "ch", "sh"}) {
    if (s.rfind(initial, 0) == 0) out.initial = initial;
  }
  if (out.initial.empty() && s != "er") {
    static const std::string kSingle = "bpmfdtnlgkhjqxrzcs";
    if (kSingle.find(s[0]) != std::string::npos) out.initial = std::string(1, s[0]);
  }
  out.final_written = ReplaceAll(s.substr(out.initial.size()), "v", "\xC3\xBC");
  out.final_canonical = CanonicalFinal(out.initial, s);
  auto it = FinalIndex().find(out.final_canonical);
  if (it == FinalIndex().end()) {
    throw std::logic_error(quoted + ": final '" + out.final_canonical +
                           "' is missing from the final table");
  }
  out.final_visemes = it->second->parts;
  return out;
}

std::vector<PinyinSyllable> ParsePinyinList(const std::string& text) {
  std::istringstream in(text);
  std::vector<PinyinSyllable> syllables;
  std::string word;
  while (in >> word) syllables.push_back(ParsePinyin(word));
  return syllables;
}

bool SyllableTiming::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!(syllable_ms > 0.0) || !std::isfinite(syllable_ms)) return fail("syllable duration must be positive");
  if (!(pause_ms >= 0.0) || !std::isfinite(pause_ms)) return fail("pause must be zero or positive");
  if (!(lead_ms >= 0.0) || !(tail_ms >= 0.0)) return fail("lead and tail silence must be zero or positive");
  if (!(initial_fraction > 0.0 && initial_fraction < 1.0)) {
    return fail("initial fraction must lie strictly between 0 and 1");
  }
  return true;
}

std::vector<Phone> SyllablePhonesSplit(const PinyinSyllable& syllable, double start_ms,
                                       double boundary_ms, double end_ms) {
  std::vector<Phone> phones;
  double t = start_ms;
  if (!syllable.initial.empty()) {
    phones.push_back({start_ms, boundary_ms, syllable.initial});
    t = boundary_ms;
  }
  const double final_ms = end_ms - t;
  for (size_t k = 0; k < syllable.final_visemes.size(); ++k) {
    const VisemePart& part = syllable.final_visemes[k];
    const double next = k + 1 == syllable.final_visemes.size() ? end_ms : t + part.fraction * final_ms;
    phones.push_back({t, next, part.viseme});
    t = next;
  }
  return phones;
}

std::vector<Phone> SyllablePhones(const PinyinSyllable& syllable, double start_ms,
                                  double end_ms, double initial_fraction) {
  const double boundary =
      syllable.initial.empty() ? start_ms : start_ms + initial_fraction * (end_ms - start_ms);
  return SyllablePhonesSplit(syllable, start_ms, boundary, end_ms);
}

Timeline LayOutSyllables(const std::vector<PinyinSyllable>& syllables,
                         const SyllableTiming& timing) {
  std::string why;
  if (!timing.IsValid(&why)) throw std::invalid_argument(why);
  Timeline timeline;
  double t = 0.0;
  auto silence = [&](double duration_ms) {
    if (duration_ms > 0.0) timeline.phones.push_back({t, t + duration_ms, kSilence});
    t += duration_ms;
  };
  silence(timing.lead_ms);
  for (size_t i = 0; i < syllables.size(); ++i) {
    if (i > 0) silence(timing.pause_ms);
    const double end = t + timing.syllable_ms;
    timeline.syllables.push_back({t, end, syllables[i].written});
    for (Phone& p : SyllablePhones(syllables[i], t, end, timing.initial_fraction)) {
      timeline.phones.push_back(std::move(p));
    }
    t = end;
  }
  silence(timing.tail_ms);
  return timeline;
}

}  // namespace dvm::model
