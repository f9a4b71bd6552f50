#include "tracking/mouth_finder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace dvm::tracking {
namespace {

// Lip pixels need half the way from the skin's pseudo-hue to the reddest few per cent's
// to seed the mouth blob, and this share of it to join a grown one (see FindMouth).
constexpr float kWeakLipShare = 0.25f;

// A frame in which the cascade finds no face is searched again padded on every side by
// 1/kFacePadShare of its larger dimension (see FindFace).
constexpr int kFacePadShare = 10;

// MouthRegion before it is cut to the frame.
cv::Rect WholeMouthRegion(const cv::Rect& face) {
  // The Haar box runs from the brows to about the chin: the mouth sits at 0.75–0.9 of its
  // height, below the nostrils (0.6–0.65), within the middle 60 %.
  return {face.x + face.width / 5, face.y + face.height * 17 / 25, face.width * 3 / 5, face.height * 9 / 25};
}

cv::Mat PseudoHue(const cv::Mat& bgr) {
  cv::Mat hue(bgr.size(), CV_32F);
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* p = bgr.ptr<uint8_t>(y);
    float* h = hue.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      h[x] = static_cast<float>(p[2]) / (static_cast<float>(p[2]) + p[1] + 1.0f);
    }
  }
  cv::GaussianBlur(hue, hue, cv::Size(3, 3), 0.0);
  return hue;
}

float Quantile(const cv::Mat& values, double fraction) {
  std::vector<float> all(values.begin<float>(), values.end<float>());
  const size_t k = static_cast<size_t>(fraction * static_cast<double>(all.size() - 1));
  std::nth_element(all.begin(), all.begin() + static_cast<long>(k), all.end());
  return all[k];
}

cv::Mat Rows(const std::vector<cv::Vec3d>& colours) {
  cv::Mat rows(static_cast<int>(colours.size()), 3, CV_64F);
  for (size_t i = 0; i < colours.size(); ++i) {
    for (int k = 0; k < 3; ++k) rows.at<double>(static_cast<int>(i), k) = colours[i][k];
  }
  return rows;
}

// The colour samples of a mouth start: upper-lip rows first, no interior yet.
ColourSamples Samples(std::vector<cv::Vec3d> upper_lip, std::vector<cv::Vec3d> lower_lip,
                      const std::vector<cv::Vec3d>& skin) {
  // The dark gap of an open mouth is not lip (a guess from the face's proportions spans it).
  DropGapPixels(&upper_lip);
  DropGapPixels(&lower_lip);
  ColourSamples samples;
  samples.upper_lip_rows = static_cast<int>(upper_lip.size());
  upper_lip.insert(upper_lip.end(), lower_lip.begin(), lower_lip.end());
  samples.lip = Rows(upper_lip);
  samples.skin = Rows(skin);
  samples.interior = cv::Mat(0, 3, CV_64F);
  return samples;
}

bool SamePixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  const size_t row_bytes = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), row_bytes) != 0) return false;
  }
  return true;
}

}  // namespace

std::string DefaultFaceCascadePath() {
  return "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
}

MouthFinder::MouthFinder(const std::string& cascade_path) {
  if (!cascade_.load(cascade_path)) {
    throw std::runtime_error("cannot load the face cascade '" + cascade_path +
                             "' (Debian package opencv-data)");
  }
}

MouthFinder MouthFinder::ForThisThread(const std::string& cascade_path) {
  thread_local std::map<std::string, MouthFinder> loaded;
  auto it = loaded.find(cascade_path);
  if (it == loaded.end()) it = loaded.emplace(cascade_path, MouthFinder(cascade_path)).first;
  return it->second;
}

std::optional<cv::Rect> MouthFinder::FindFace(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1);
  std::lock_guard<std::mutex> lock(last_->mutex);
  if (!SamePixels(gray, last_->gray)) {
    last_->face = DetectFace(gray);
    gray.copyTo(last_->gray);
  }
  return last_->face;
}

std::optional<cv::Rect> MouthFinder::DetectFace(const cv::Mat& gray) {
  std::vector<cv::Rect> faces;
  const int smallest = std::max(24, std::min(gray.cols, gray.rows) / 6);
  cascade_.detectMultiScale(gray, faces, 1.1, 4, 0, cv::Size(smallest, smallest));
  if (faces.empty()) {
    // A close-up's face runs off the frame (the forehead cut by the top edge, the chin by
    // the bottom), and the cascade's windows must hold the whole face: on a 1920×1080
    // `dvm render` of the photo face with a 300 px mouth it found the face on 6 of the
    // first 16 frames. With the frame's edges replicated outwards by a tenth of its size
    // it found it on all 16. Only a face whose mouth region lies mostly in the frame counts.
    const int pad = std::max(gray.cols, gray.rows) / kFacePadShare;
    cv::Mat padded;
    cv::copyMakeBorder(gray, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
    std::vector<cv::Rect> found;
    cascade_.detectMultiScale(padded, found, 1.1, 4, 0, cv::Size(smallest, smallest));
    for (cv::Rect face : found) {
      face.x -= pad;
      face.y -= pad;
      const cv::Rect whole = WholeMouthRegion(face);
      if (!whole.empty() && MouthRegion(face, gray.size()).area() >= 0.5 * whole.area()) faces.push_back(face);
    }
    if (faces.empty()) return std::nullopt;
  }
  return *std::max_element(faces.begin(), faces.end(),
                           [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
}

cv::Rect MouthFinder::MouthRegion(const cv::Rect& face, const cv::Size& frame) {
  return WholeMouthRegion(face) & cv::Rect(0, 0, frame.width, frame.height);
}

std::optional<MouthStart> MouthFinder::FindMouth(const cv::Mat& bgr, const cv::Rect& wanted, bool grow) {
  CV_Assert(bgr.type() == CV_8UC3);
  const cv::Rect region = wanted & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (region.width < 8 || region.height < 6) return std::nullopt;
  const cv::Mat patch = bgr(region);
  cv::Mat hue = PseudoHue(patch);
  // Dark pixels (an open mouth, nostrils, a moustache) have an unstable hue: they are
  // not lip candidates.
  cv::Mat luma;
  cv::cvtColor(patch, luma, cv::COLOR_BGR2GRAY);
  luma.convertTo(luma, CV_32F);
  const float dark = 0.6f * Quantile(luma, 0.5);
  // Skin fills most of the region: its level is the median; lips are the red tail.
  const float skin = Quantile(hue, 0.5f);
  const float lip = Quantile(hue, 0.97f);
  if (!(lip > skin + 0.01f)) return std::nullopt;
  cv::Mat mask = (hue > 0.5f * (skin + lip)) & (luma > dark);
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1;
  double best_score = 0.0;
  for (int k = 1; k < count; ++k) {
    const double area = stats.at<int>(k, cv::CC_STAT_AREA);
    const double width = stats.at<int>(k, cv::CC_STAT_WIDTH);
    const double height = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    if (area < 12.0 || width < 6.0 || width < height) continue;  // a mouth is wider than tall
    const double off_centre = std::abs(centroids.at<double>(k, 0) - 0.5 * region.width) / region.width;
    const double score = area * width * std::max(0.0, 1.0 - 2.0 * off_centre);
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  if (best < 0) return std::nullopt;
  // An open mouth shows two lips: join the blobs above or below the best one that share
  // most of its columns.
  cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
               stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  cv::Mat blob = labels == best;
  for (int k = 1; k < count; ++k) {
    if (k == best) continue;
    const cv::Rect other(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                         stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
    const int shared = std::min(box.x + box.width, other.x + other.width) - std::max(box.x, other.x);
    const int gap = std::max(other.y - (box.y + box.height), box.y - (other.y + other.height));
    if (shared > 0.5 * std::min(box.width, other.width) && gap < 0.35 * box.width &&
        other.width > 0.4 * box.width && stats.at<int>(k, cv::CC_STAT_AREA) >= 12) {
      box |= other;
      blob |= labels == k;
    }
  }
  // Hysteresis (as Canny's edges): lip pixels less red than the threshold join the blob
  // when they touch it, within its columns. An upper lip in shadow, or one paler than the
  // lower, otherwise falls out of a blob set by the reddest few per cent, and a start
  // from the lower lip alone converges to a mouth without its upper lip. (Not always:
  // on real faces the grown blob can take in reddish skin by the lips.)
  if (grow) {
    cv::Mat weak = (hue > skin + kWeakLipShare * (lip - skin)) & (luma > dark);
    weak.colRange(0, box.x).setTo(0);
    weak.colRange(box.x + box.width, weak.cols).setTo(0);
    cv::Mat weak_labels;
    const int weak_count = cv::connectedComponents(weak, weak_labels, 8, CV_32S);
    // Touching across the closed lips' seam too, which is darker than any lip.
    cv::Mat reach;
    const int seam = std::max(3, static_cast<int>(0.1 * box.width) | 1);
    cv::dilate(blob, reach, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, seam)));
    std::vector<uint8_t> touches(static_cast<size_t>(weak_count), 0);
    for (int y = 0; y < blob.rows; ++y) {
      const uint8_t* b = reach.ptr<uint8_t>(y);
      const int* l = weak_labels.ptr<int>(y);
      for (int x = 0; x < blob.cols; ++x) {
        if (b[x] != 0 && l[x] > 0) touches[static_cast<size_t>(l[x])] = 1;
      }
    }
    for (int y = 0; y < blob.rows; ++y) {
      uint8_t* b = blob.ptr<uint8_t>(y);
      const int* l = weak_labels.ptr<int>(y);
      for (int x = 0; x < blob.cols; ++x) {
        if (l[x] > 0 && touches[static_cast<size_t>(l[x])] != 0) b[x] = 255;
      }
    }
    box = cv::boundingRect(blob);
  }
  const int bx = box.x, by = box.y, bw = box.width, bh = box.height;

  MouthStart start;
  start.lips.centre_x_px = region.x + bx + 0.5 * (bw - 1);
  start.lips.centre_y_px = region.y + by + 0.5 * (bh - 1);
  start.lips.half_width_px = 0.5 * bw;
  start.lips.outer_upper_px = std::max(1.5, 0.5 * bh);
  start.lips.outer_lower_px = std::max(1.5, 0.5 * bh);
  start.lips.inner_half_width_px = 0.75 * start.lips.half_width_px;

  cv::Mat core, near;
  cv::erode(blob, core, cv::Mat());
  cv::dilate(blob, near, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  std::vector<cv::Vec3d> lips, lower_lips, skin_pixels;
  const double middle = by + 0.5 * (bh - 1);
  for (int y = 0; y < patch.rows; ++y) {
    const uint8_t* p = patch.ptr<uint8_t>(y);
    for (int x = 0; x < patch.cols; ++x) {
      const cv::Vec3d colour(p[3 * x], p[3 * x + 1], p[3 * x + 2]);
      if (core.at<uint8_t>(y, x) != 0) {
        (y < middle ? lips : lower_lips).push_back(colour);
      } else if (near.at<uint8_t>(y, x) == 0) {
        skin_pixels.push_back(colour);
      }
    }
  }
  start.samples = Samples(std::move(lips), std::move(lower_lips), skin_pixels);
  return start;
}

MouthStart MouthFinder::GuessFromFace(const cv::Mat& bgr, const cv::Rect& face) {
  MouthStart start;
  start.lips.centre_x_px = face.x + 0.5 * face.width;
  start.lips.centre_y_px = face.y + 0.8 * face.height;
  start.lips.half_width_px = 0.17 * face.width;
  start.lips.outer_upper_px = 0.035 * face.width;
  start.lips.outer_lower_px = 0.045 * face.width;
  start.lips.inner_half_width_px = 0.75 * start.lips.half_width_px;
  std::vector<cv::Vec3d> lips, lower_lips, skin;
  const double a = start.lips.half_width_px, b = 0.5 * (start.lips.outer_upper_px + start.lips.outer_lower_px);
  const cv::Rect box = cv::Rect(static_cast<int>(start.lips.centre_x_px - 1.6 * a),
                                static_cast<int>(start.lips.centre_y_px - 3.0 * b),
                                static_cast<int>(3.2 * a) + 1, static_cast<int>(6.0 * b) + 1) &
                       cv::Rect(0, 0, bgr.cols, bgr.rows);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uint8_t* p = bgr.ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      const double dx = (x - start.lips.centre_x_px) / a, dy = (y - start.lips.centre_y_px) / b;
      const double r2 = dx * dx + dy * dy;
      const cv::Vec3d colour(p[3 * x], p[3 * x + 1], p[3 * x + 2]);
      if (r2 < 0.5) {
        (dy < 0.0 ? lips : lower_lips).push_back(colour);
      } else if (r2 > 2.0 && std::abs(dx) < 1.2) {
        skin.push_back(colour);
      }
    }
  }
  start.samples = Samples(std::move(lips), std::move(lower_lips), skin);
  return start;
}

}  // namespace dvm::tracking
