#include "report/animation.hpp"

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "report/plot_canvas.hpp"

namespace dpslam::report {
namespace {


constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

struct Chunk {
  std::string type;
  std::vector<std::uint8_t> data;
};

std::uint32_t ReadU32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void PutU16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

std::vector<Chunk> ParsePng(const std::vector<std::uint8_t>& png) {
  if (png.size() < 8 || !std::equal(png.begin(), png.begin() + 8, kPngSignature)) {
    throw std::invalid_argument("AssembleApng: a frame is not PNG");
  }
  std::vector<Chunk> chunks;
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const std::uint32_t length = ReadU32(&png[at]);
    if (at + 12 + length > png.size()) throw std::invalid_argument("AssembleApng: truncated PNG");
    Chunk c;
    c.type.assign(reinterpret_cast<const char*>(&png[at + 4]), 4);
    c.data.assign(png.begin() + static_cast<std::ptrdiff_t>(at + 8),
                  png.begin() + static_cast<std::ptrdiff_t>(at + 8 + length));
    chunks.push_back(std::move(c));
    at += 12 + length;
  }
  return chunks;
}

void PutChunk(std::vector<std::uint8_t>& out, const std::string& type,
              const std::vector<std::uint8_t>& data) {
  PutU32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type.begin(), type.end());
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, &out[type_at], static_cast<uInt>(out.size() - type_at));
  PutU32(out, static_cast<std::uint32_t>(crc));
}

// The growing map: per cell, traversals and hits of the scans laid down so far.
class GrowingMap {
 public:
  GrowingMap(double x0, double y0, double resolution_m, int width, int height)
      : x0_(x0), y0_(y0), res_(resolution_m), width_(width), height_(height),
        passes_(static_cast<std::size_t>(width) * height, 0),
        hits_(static_cast<std::size_t>(width) * height, 0) {}

  void AddScan(const LaserScan& scan, const Pose2& robot, std::size_t stride) {
    const Pose2 laser = robot * scan.robot_T_laser;
    for (std::size_t i = 0; i < scan.size(); i += stride) {
      const bool no_return = scan.IsNoReturn(i);
      const double r = no_return ? scan.max_range_m : scan.ranges_m[i];
      if (!std::isfinite(r)) continue;
      const double a = laser.theta + scan.BeamAngle(i);
      Trace(laser.x, laser.y, laser.x + r * std::cos(a), laser.y + r * std::sin(a), !no_return);
    }
  }

  // Grey levels: unknown 205, then from white (free) to black (a wall).
  cv::Mat Render() const {
    cv::Mat image(height_, width_, CV_8UC3);
    for (int v = 0; v < height_; ++v) {
      for (int u = 0; u < width_; ++u) {
        const std::size_t k = Index(u, height_ - 1 - v);
        const double n = passes_[k] + hits_[k];
        std::uint8_t grey = 205;
        if (n > 0) {
          const double p = hits_[k] / n;
          grey = static_cast<std::uint8_t>(std::lround(250.0 * (1.0 - std::min(1.0, 2.5 * p))));
        }
        image.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
      }
    }
    return image;
  }

 private:
  std::size_t Index(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(col);
  }
  // Cells along the segment (sampled at half a cell), the last one a hit when `hit`.
  void Trace(double ax, double ay, double bx, double by, bool hit) {
    const double length = std::hypot(bx - ax, by - ay);
    const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * length / res_)));
    int last_col = -1, last_row = -1;
    for (int s = 0; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      const int col = static_cast<int>(std::floor((ax + f * (bx - ax) - x0_) / res_));
      const int row = static_cast<int>(std::floor((ay + f * (by - ay) - y0_) / res_));
      if (col == last_col && row == last_row) continue;
      last_col = col, last_row = row;
      if (col < 0 || row < 0 || col >= width_ || row >= height_) continue;
      if (s == steps && hit) {
        ++hits_[Index(col, row)];
      } else {
        ++passes_[Index(col, row)];
      }
    }
  }

  double x0_, y0_, res_;
  int width_, height_;
  std::vector<std::uint32_t> passes_, hits_;
};

}  // namespace

std::vector<std::uint8_t> AssembleApng(const std::vector<ApngFrame>& frames) {
  if (frames.empty()) throw std::invalid_argument("AssembleApng: no frames");
  std::vector<std::uint8_t> out(std::begin(kPngSignature), std::end(kPngSignature));
  std::uint32_t sequence = 0;
  std::vector<std::uint8_t> first_header;
  std::uint32_t canvas_w = 0, canvas_h = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::vector<Chunk> chunks = ParsePng(frames[f].png);
    if (chunks.empty() || chunks[0].type != "IHDR" || chunks[0].data.size() != 13) {
      throw std::invalid_argument("AssembleApng: a frame has no IHDR");
    }
    const std::vector<std::uint8_t>& header = chunks[0].data;
    const std::uint32_t w = ReadU32(&header[0]), h = ReadU32(&header[4]);
    if (f == 0) {
      if (frames[0].x != 0 || frames[0].y != 0) {
        throw std::invalid_argument("AssembleApng: the first frame must sit at (0, 0)");
      }
      first_header = header;
      canvas_w = w, canvas_h = h;
      PutChunk(out, "IHDR", header);
      std::vector<std::uint8_t> actl;
      PutU32(actl, static_cast<std::uint32_t>(frames.size()));
      PutU32(actl, 0);  // loop for ever
      PutChunk(out, "acTL", actl);
    } else if (!std::equal(header.begin() + 8, header.end(), first_header.begin() + 8)) {
      throw std::invalid_argument("AssembleApng: frames differ in colour type or depth");
    }
    if (frames[f].x < 0 || frames[f].y < 0 || frames[f].x + w > canvas_w ||
        frames[f].y + h > canvas_h) {
      throw std::invalid_argument("AssembleApng: a frame lies outside the canvas");
    }
    std::vector<std::uint8_t> fctl;
    PutU32(fctl, sequence++);
    PutU32(fctl, w);
    PutU32(fctl, h);
    PutU32(fctl, static_cast<std::uint32_t>(frames[f].x));
    PutU32(fctl, static_cast<std::uint32_t>(frames[f].y));
    PutU16(fctl, static_cast<std::uint16_t>(std::clamp(frames[f].delay_ms, 1, 65535)));
    PutU16(fctl, 1000);
    fctl.push_back(0);                 // dispose: none
    fctl.push_back(f == 0 ? 0 : 1);    // blend: source for the first, over for the rest
    PutChunk(out, "fcTL", fctl);
    for (const Chunk& c : chunks) {
      if (c.type != "IDAT") continue;
      if (f == 0) {
        PutChunk(out, "IDAT", c.data);
      } else {
        std::vector<std::uint8_t> data;
        PutU32(data, sequence++);
        data.insert(data.end(), c.data.begin(), c.data.end());
        PutChunk(out, "fdAT", data);
      }
    }
  }
  PutChunk(out, "IEND", {});
  return out;
}

std::vector<std::uint8_t> DrawAnimationApng(const AnimationInputs& in) {
  if (in.scans.empty()) throw std::invalid_argument("DrawAnimationApng: no scans");
  if (in.estimate.size() != in.scans.size() || in.scan_times_s.size() != in.scans.size()) {
    throw std::invalid_argument("DrawAnimationApng: one pose and time per scan needed");
  }
  const bool with_truth = in.truth.size() == in.scans.size();
  // Extent: every pose, plus the laser's reach around the estimate (returns only).
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto include = [&](double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (std::size_t s = 0; s < in.scans.size(); ++s) {
    const Pose2 laser = in.estimate[s] * in.scans[s].robot_T_laser;
    include(laser.x, laser.y);
    if (with_truth) include(in.truth[s].x, in.truth[s].y);
    for (std::size_t i = 0; i < in.scans[s].size(); i += 8) {
      if (in.scans[s].IsNoReturn(i)) continue;
      const double a = laser.theta + in.scans[s].BeamAngle(i);
      include(laser.x + in.scans[s].ranges_m[i] * std::cos(a),
              laser.y + in.scans[s].ranges_m[i] * std::sin(a));
    }
  }
  const double margin = 0.03 * std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const double res = std::max({x1 - x0, y1 - y0}) / std::max(100, in.max_side_px);
  const int width = static_cast<int>(std::ceil((x1 - x0) / res));
  const int height = static_cast<int>(std::ceil((y1 - y0) / res));
  const int strip_h = 26;  // the caption line below the map
  GrowingMap map(x0, y0, res, width, height);
  auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - x0) / res)),
                     static_cast<int>(std::lround((y1 - y) / res)));
  };

  const std::size_t frames = std::max<std::size_t>(1, std::min(in.max_frames, in.scans.size()));
  std::vector<ApngFrame> apng;
  cv::Mat previous;
  std::size_t next_scan = 0, particle_at = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    const std::size_t upto = frames == 1 ? in.scans.size() - 1
                                         : f * (in.scans.size() - 1) / (frames - 1);
    for (; next_scan <= upto; ++next_scan) {
      map.AddScan(in.scans[next_scan], in.estimate[next_scan], in.beam_stride);
    }
    const double now_s = in.scan_times_s[upto];
    cv::Mat frame(height + strip_h, width, CV_8UC3, kWhite);
    map.Render().copyTo(frame(cv::Rect(0, 0, width, height)));
    // The current scan's rays: returns light red, max range lighter.
    const LaserScan& scan = in.scans[upto];
    const Pose2 laser = in.estimate[upto] * scan.robot_T_laser;
    for (std::size_t i = 0; i < scan.size(); i += 3) {
      const bool no_return = scan.IsNoReturn(i);
      const double r = no_return ? scan.max_range_m : scan.ranges_m[i];
      if (!std::isfinite(r)) continue;
      const double a = laser.theta + scan.BeamAngle(i);
      cv::line(frame, pixel(laser.x, laser.y),
               pixel(laser.x + r * std::cos(a), laser.y + r * std::sin(a)),
               no_return ? cv::Scalar(235, 225, 250) : cv::Scalar(170, 170, 245), 1, cv::LINE_AA);
    }
    auto polyline = [&](const std::vector<Pose2>& path, const cv::Scalar& colour, int thickness) {
      std::vector<cv::Point> points;
      for (std::size_t s = 0; s <= upto; ++s) points.push_back(pixel(path[s].x, path[s].y));
      cv::polylines(frame, points, false, colour, thickness, cv::LINE_AA);
    };
    if (with_truth) polyline(in.truth, Bgr(kTruthColour), 4);
    polyline(in.estimate, Bgr(kEstimateColour), 1);
    while (particle_at + 1 < in.particles.size() && in.particles[particle_at + 1].scan <= upto) {
      ++particle_at;
    }
    std::size_t distinct = 0;
    if (!in.particles.empty() && in.particles[particle_at].scan <= upto) {
      const std::vector<Pose2>& poses = in.particles[particle_at].poses;
      for (const Pose2& p : poses) cv::circle(frame, pixel(p.x, p.y), 2, cv::Scalar(180, 90, 20), cv::FILLED);
      distinct = poses.size();
    }
    const Pose2& now = in.estimate[upto];
    cv::circle(frame, pixel(now.x, now.y), 5, Bgr(kEstimateColour), 2, cv::LINE_AA);
    cv::line(frame, pixel(now.x, now.y),
             pixel(now.x + 0.5 * std::cos(now.theta), now.y + 0.5 * std::sin(now.theta)),
             Bgr(kEstimateColour), 2, cv::LINE_AA);
    if (with_truth) {
      for (const EventMark& e : in.events) {
        if (e.time_s > now_s) continue;
        const auto at = std::lower_bound(in.scan_times_s.begin(), in.scan_times_s.end(), e.time_s);
        const std::size_t s = std::min<std::size_t>(at - in.scan_times_s.begin(), in.scans.size() - 1);
        const KindStyle style = StyleOfKind(e.kind);
        DrawMarker(frame, pixel(in.truth[s].x, in.truth[s].y), style.marker, style.colour,
                   e.kind == "contact" ? 3 : 6, 2);
      }
    }
    const bool lost = in.lost_at_s && *in.lost_at_s <= now_s;
    if (lost) {
      const auto at = std::lower_bound(in.scan_times_s.begin(), in.scan_times_s.end(), *in.lost_at_s);
      const std::size_t s = std::min<std::size_t>(at - in.scan_times_s.begin(), in.scans.size() - 1);
      const Pose2& p = with_truth ? in.truth[s] : in.estimate[s];
      DrawMarker(frame, pixel(p.x, p.y), Marker::kCross, kLost, 10, 3);
    }
    std::string caption = fmt::format("t = {:.1f} s   scan {} of {}", now_s - in.scan_times_s[0],
                                      upto + 1, in.scans.size());
    if (distinct > 0) caption += fmt::format("   particles: {}", distinct);
    if (lost) caption += "   LOST TRACK";
    const std::string key = with_truth ? "   grey: truth, red: estimate, blue: particles"
                                       : "   red: estimate, blue: particles";
    if (TextSize(caption + key).width + 12 <= width) caption += key;
    Text(frame, caption, {6, height + 18}, 0.45, lost ? kLost : kBlack);

    // RGBA; after the first frame only the changed pixels (the rest transparent), cropped.
    cv::Mat rgba;
    cv::cvtColor(frame, rgba, cv::COLOR_BGR2BGRA);
    ApngFrame out;
    out.delay_ms = f + 1 == frames ? in.last_frame_ms : in.frame_ms;
    if (previous.empty()) {
      out.png = EncodePng(rgba);
    } else {
      cv::Mat changed;
      cv::Mat diff;
      cv::absdiff(frame, previous, diff);
      cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
      cv::Rect box = cv::boundingRect(changed);
      if (box.area() == 0) box = cv::Rect(0, 0, 1, 1);
      cv::Mat region = rgba(box).clone();
      for (int v = 0; v < box.height; ++v) {
        for (int u = 0; u < box.width; ++u) {
          if (changed.at<std::uint8_t>(box.y + v, box.x + u) == 0) {
            region.at<cv::Vec4b>(v, u) = cv::Vec4b(0, 0, 0, 0);
          }
        }
      }
      out.png = EncodePng(region);
      out.x = box.x;
      out.y = box.y;
    }
    apng.push_back(std::move(out));
    previous = frame;
  }
  return AssembleApng(apng);
}

}  // namespace dpslam::report
