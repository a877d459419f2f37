// SVG pictures of the report, written directly (docs/eval.md).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <Eigen/Geometry>

#include <Eigen/LU>

#include "eval.h"

namespace primgrasp::eval {
namespace {

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

const char* kPalette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4",
                          "#46f0f0", "#f032e6", "#bcf60c", "#008080", "#9a6324"};

// Projects base-frame points through camera_to_base^-1 and the pinhole.
struct Projector {
  Eigen::Matrix4d base_to_camera;
  double fx, fy, cx, cy;
  bool operator()(const Eigen::Vector3d& p_base, double& u, double& v) const {
    const Eigen::Vector3d p =
        base_to_camera.topLeftCorner<3, 3>() * p_base + base_to_camera.topRightCorner<3, 1>();
    if (p.z() <= 1e-3) return false;
    u = fx * p.x() / p.z() + cx;
    v = fy * p.y() / p.z() + cy;
    return true;
  }
};

void polyline(std::ostringstream& s, const Projector& proj, const std::vector<Eigen::Vector3d>& pts,
              const std::string& colour, double width, bool closed) {
  std::ostringstream d;
  int n = 0;
  for (const Eigen::Vector3d& p : pts) {
    double u, v;
    if (!proj(p, u, v)) continue;
    d << (n++ ? " " : "") << std::fixed << std::setprecision(1) << u << "," << v;
  }
  if (n < 2) return;
  s << "<" << (closed ? "polygon" : "polyline") << " points=\"" << d.str()
    << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\"/>\n";
}

std::vector<Eigen::Vector3d> circle(const Eigen::Vector3d& c, const Eigen::Vector3d& axis,
                                    double r) {
  const Eigen::Vector3d a = axis.normalized();
  Eigen::Vector3d u = a.unitOrthogonal();
  const Eigen::Vector3d w = a.cross(u);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 48; ++k) {
    const double t = 2 * M_PI * k / 48;
    pts.push_back(c + r * (std::cos(t) * u + std::sin(t) * w));
  }
  return pts;
}

void draw_primitive(std::ostringstream& s, const Projector& proj, const PrimitiveModel& m) {
  const std::string colour = "#000000";
  if (m.type == "sphere") {
    const Eigen::Vector3d c = m.vec3("center");
    const double r = m.scalar("radius");
    for (const Eigen::Vector3d axis :
         {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}) {
      polyline(s, proj, circle(c, axis, r), colour, 1.2, true);
    }
  } else if (m.type == "cylinder") {
    const Eigen::Vector3d a = m.vec3("axis").normalized();
    const Eigen::Vector3d c = m.vec3("point");
    const double r = m.scalar("radius"), h = m.scalar("height");
    const auto top = circle(c + a * h / 2, a, r), bottom = circle(c - a * h / 2, a, r);
    polyline(s, proj, top, colour, 1.2, true);
    polyline(s, proj, bottom, colour, 1.2, true);
    for (int k = 0; k < 48; k += 12) polyline(s, proj, {top[k], bottom[k]}, colour, 1.2, false);
  } else if (m.type == "box") {
    const std::vector<double>* ax = m.find("obb_axes");
    const Eigen::Vector3d c = m.vec3("obb_center"), e = m.vec3("obb_extents");
    if (ax == nullptr || ax->size() != 9) return;
    Eigen::Matrix3d A;  // rows = axes
    for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = (*ax)[static_cast<std::size_t>(i)];
    auto corner = [&](int k) {
      Eigen::Vector3d p = c;
      for (int i = 0; i < 3; ++i) p += ((k >> i) & 1 ? 0.5 : -0.5) * e[i] * A.row(i).transpose();
      return p;
    };
    for (int k = 0; k < 8; ++k)
      for (int i = 0; i < 3; ++i)
        if (!((k >> i) & 1))
          polyline(s, proj, {corner(k), corner(k | (1 << i))}, colour, 1.2, false);
  }
}

void draw_grasp(std::ostringstream& s, const Projector& proj, const Grasp& g) {
  const Eigen::Matrix3d R = g.pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d o = g.pose.topRightCorner<3, 1>();
  const double len = 0.05;
  const char* colours[] = {"#d00000", "#00a000", "#0000d0"};  // tool x, y, z
  for (int i = 0; i < 3; ++i) polyline(s, proj, {o, o + len * R.col(i)}, colours[i], 2.0, false);
  polyline(s, proj, {g.g1, g.g2}, "#ff9900", 1.5, false);
  double u, v;
  if (proj(o, u, v)) {
    s << "<text x=\"" << u + 4 << "\" y=\"" << v - 4 << "\" font-size=\"9\">" << esc(g.label)
      << "</text>\n";
  }
}

}  // namespace

std::string confusion_svg(const std::vector<std::vector<int>>& m) {
  const auto& rows = expected_classes();
  const auto& cols = detected_classes();
  const int cell = 70, left = 110, top = 70;
  std::ostringstream s;
  const int w = left + cell * static_cast<int>(cols.size()) + 20,
            h = top + cell * static_cast<int>(rows.size()) + 40;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"10\" y=\"20\" font-size=\"14\">classification: expected (rows) vs detected "
       "(columns)</text>\n";
  for (std::size_t c = 0; c < cols.size(); ++c) {
    s << "<text x=\"" << left + cell * c + cell / 2 << "\" y=\"" << top - 10
      << "\" font-size=\"12\" text-anchor=\"middle\">" << cols[c] << "</text>\n";
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int total = 0;
    for (int v : m[r]) total += v;
    s << "<text x=\"" << left - 8 << "\" y=\"" << top + cell * r + cell / 2 + 4
      << "\" font-size=\"12\" text-anchor=\"end\">" << rows[r] << " (" << total << ")</text>\n";
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double share = total > 0 ? static_cast<double>(m[r][c]) / total : 0.0;
      const int shade = static_cast<int>(std::lround(255 * (1 - share)));
      s << "<rect x=\"" << left + cell * c << "\" y=\"" << top + cell * r << "\" width=\"" << cell
        << "\" height=\"" << cell << "\" fill=\"rgb(" << shade << "," << shade
        << ",255)\" stroke=\"#888\"/>\n";
      s << "<text x=\"" << left + cell * c + cell / 2 << "\" y=\"" << top + cell * r + cell / 2 + 5
        << "\" font-size=\"14\" text-anchor=\"middle\" fill=\"" << (share > 0.5 ? "white" : "black")
        << "\">" << m[r][c] << "</text>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

std::string scene_svg(const PointCloud& cloud, const Detection& d, const std::string& title,
                      double fx, double fy, double cx, double cy) {
  const int stride = 4;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  std::vector<int> owner(cloud.size(), -1);
  for (std::size_t k = 0; k < d.objects.size(); ++k)
    for (int i : d.objects[k].indices) owner[static_cast<std::size_t>(i)] = static_cast<int>(k);
  std::vector<char> plane(cloud.size(), 0);
  for (int i : d.support_plane.inliers) plane[static_cast<std::size_t>(i)] = 1;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h + 24
    << "\" viewBox=\"0 -24 " << w << " " << h + 24 << "\" font-family=\"sans-serif\">\n"
    << "<style>rect{width:" << stride << "px;height:" << stride
    << "px}.t{fill:#c8c8c8}.b{fill:#eeeeee}";
  for (int k = 0; k < 10; ++k) s << ".o" << k << "{fill:" << kPalette[k] << "}";
  s << "</style>\n<rect x=\"0\" y=\"-24\" style=\"width:100%;height:100%\" fill=\"white\"/>\n"
    << "<text x=\"4\" y=\"-8\" font-size=\"12\">" << esc(title) << "</text>\n";
  // Camera view: one square per stride x stride pixel block (organized clouds only).
  if (cloud.organized()) {
    for (int v = 0; v < h; v += stride) {
      for (int u = 0; u < w; u += stride) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        if (!cloud.points[i].allFinite()) continue;
        std::string cls = owner[i] >= 0 ? "o" + std::to_string(owner[i] % 10)
                          : plane[i]    ? "t"
                                        : "b";
        s << "<rect x=\"" << u << "\" y=\"" << v << "\" class=\"" << cls << "\"/>";
      }
      s << "\n";
    }
  }
  Projector proj{d.camera_to_base.inverse(), fx, fy, cx, cy};
  for (const DetectedObject& o : d.objects) {
    if (o.primitive) draw_primitive(s, proj, *o.primitive);
    for (const Grasp& g : o.grasps) draw_grasp(s, proj, g);
  }
  s << "</svg>\n";
  return s.str();
}

namespace {

// Convex hull of 2D points (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> hull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// A solid's projected outline and mean depth.
struct Drawn {
  double depth = 0;
  std::vector<Eigen::Vector2d> outline;
  const SvgSolid* solid = nullptr;
};

std::vector<Drawn> project_solids(const std::vector<SvgSolid>& solids, const Projector& proj) {
  std::vector<Drawn> drawn;
  for (const SvgSolid& solid : solids) {
    Drawn d;
    d.solid = &solid;
    std::vector<Eigen::Vector2d> uv;
    for (const Eigen::Vector3d& p : solid.points) {
      double u, v;
      if (!proj(p, u, v)) continue;
      uv.emplace_back(u, v);
      d.depth += (proj.base_to_camera.topLeftCorner<3, 3>() * p).z();
    }
    if (uv.size() < 3) continue;
    d.depth /= static_cast<double>(uv.size());
    d.outline = hull2d(uv);
    drawn.push_back(std::move(d));
  }
  // The background first, then the farthest first (painter's order).
  std::sort(drawn.begin(), drawn.end(), [](const Drawn& a, const Drawn& b) {
    if (a.solid->background != b.solid->background) return a.solid->background;
    return a.depth > b.depth;
  });
  return drawn;
}

}  // namespace

std::string solids_svg(const std::vector<SvgSolid>& solids, const Eigen::Matrix4d& camera_to_base,
                       const std::string& title, double fx, double fy, double cx, double cy,
                       int width, int height) {
  const Projector proj{camera_to_base.inverse(), fx, fy, cx, cy};
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
    << height + 24 << "\" viewBox=\"0 -24 " << width << " " << height + 24
    << "\" font-family=\"sans-serif\">\n<rect x=\"0\" y=\"-24\" width=\"100%\" height=\"100%\" "
       "fill=\"white\"/>\n<text x=\"4\" y=\"-8\" font-size=\"11\">"
    << esc(title) << "</text>\n";
  for (const Drawn& d : project_solids(solids, proj)) {
    s << "<polygon points=\"";
    for (std::size_t i = 0; i < d.outline.size(); ++i) {
      s << (i ? " " : "") << std::fixed << std::setprecision(1) << d.outline[i].x() << ","
        << d.outline[i].y();
    }
    s << "\" fill=\"" << d.solid->colour << "\" stroke=\"#333\" stroke-width=\"0.4\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string bar_chart_svg(const std::vector<std::string>& labels,
                          const std::vector<BarSeries>& series, const std::string& title) {
  const int left = 170, bar = 9, gap = 6, plot = 420, top = 40;
  const int row = bar * static_cast<int>(series.size()) + gap;
  const int height = top + row * static_cast<int>(labels.size()) + 40;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + plot + 30 << "\" height=\""
    << height
    << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" "
       "fill=\"white\"/>\n<text x=\"10\" y=\"18\" font-size=\"13\">"
    << esc(title) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    s << "<rect x=\"" << left + 130 * k << "\" y=\"26\" width=\"10\" height=\"8\" fill=\""
      << series[k].colour << "\"/><text x=\"" << left + 130 * k + 14
      << "\" y=\"34\" font-size=\"10\">" << esc(series[k].name) << "</text>\n";
  }
  for (int p = 0; p <= 100; p += 25) {
    const int x = left + plot * p / 100;
    s << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << height - 30
      << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << height - 16
      << "\" font-size=\"10\" text-anchor=\"middle\">" << p << "%</text>\n";
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int y = top + row * static_cast<int>(i);
    s << "<text x=\"" << left - 6 << "\" y=\"" << y + row / 2 + 3
      << "\" font-size=\"10\" text-anchor=\"end\">" << esc(labels[i]) << "</text>\n";
    for (std::size_t k = 0; k < series.size(); ++k) {
      const double v = i < series[k].percent.size() ? series[k].percent[i] : kNaN;
      if (!std::isfinite(v)) continue;
      s << "<rect x=\"" << left << "\" y=\"" << y + bar * static_cast<int>(k) << "\" width=\""
        << std::fixed << std::setprecision(1) << plot * std::clamp(v, 0.0, 100.0) / 100
        << "\" height=\"" << bar - 1 << "\" fill=\"" << series[k].colour << "\"/>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace primgrasp::eval
