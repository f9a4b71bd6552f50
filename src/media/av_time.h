#pragma once
// The one conversion of FFmpeg stream timestamps to ms, for the video and the audio readers
// alike, so that their times of one file compare directly:
//   ms = value × time_base × 1000
// formed as value × 1000 × num / den with one rounding, so that a time of a whole number of
// ms comes out whole (1880, not 1880.0000000000002 through av_q2d's 1/12800).

#include <cstdint>

extern "C" {
#include <libavutil/rational.h>
}

namespace dvm::media {

inline double TimestampToMs(int64_t value, AVRational time_base) {
  return static_cast<double>(value) * 1000.0 * time_base.num / time_base.den;
}

}  // namespace dvm::media
