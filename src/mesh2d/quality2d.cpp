/// quality2d and its SVG histograms (quality.hpp).

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "delmesh/mesh2d/quality.hpp"
#include "io/atomic_file.hpp"

namespace delmesh::mesh2d {

std::size_t Quality2D::below(double degrees) const {
  return static_cast<std::size_t>(
      std::count_if(min_angles.begin(), min_angles.end(), [&](double a) { return a < degrees; }));
}

Quality2D quality2d(const Mesh2D& mesh) {
  Quality2D q;
  q.triangles = mesh.num_triangles();
  q.min_angle = 180;
  q.min_area = q.shortest_edge = INFINITY;
  q.min_angles.resize(q.triangles);
  for (std::size_t t = 0; t < q.triangles; ++t) {
    const double* p[3];
    for (int i = 0; i < 3; ++i) p[i] = &mesh.points[2 * mesh.triangles[3 * t + i]];
    double tmin = 180;
    for (int i = 0; i < 3; ++i) {
      const double* a = p[i];
      const double* b = p[(i + 1) % 3];
      const double* c = p[(i + 2) % 3];
      const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
      const double ang = std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy) * 180 / M_PI;
      tmin = std::min(tmin, ang);
      q.min_angle = std::min(q.min_angle, ang);
      q.max_angle = std::max(q.max_angle, ang);
      ++q.angle_histogram[std::min<std::size_t>(17, static_cast<std::size_t>(ang / 10))];
      const double len = std::hypot(ux, uy);
      q.shortest_edge = std::min(q.shortest_edge, len);
      q.longest_edge = std::max(q.longest_edge, len);
    }
    q.min_angles[t] = tmin;
    ++q.min_angle_histogram[std::min<std::size_t>(11, static_cast<std::size_t>(tmin / 5))];
    const double area = 0.5 * std::fabs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                                        (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    q.min_area = std::min(q.min_area, area);
    q.max_area = std::max(q.max_area, area);
  }
  if (q.triangles == 0) q.min_angle = q.min_area = q.shortest_edge = 0;
  return q;
}

namespace {

void histogram(std::string& s, double x0, const char* title, const std::size_t* counts,
               std::size_t bins, double bin_width) {
  const double w = 440, h = 220, base = 290;
  std::size_t top = 1;
  for (std::size_t i = 0; i < bins; ++i) top = std::max(top, counts[i]);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<text x=\"%.0f\" y=\"50\" class=\"subtitle\">%s</text>\n"
                "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.0f\" y2=\"%.0f\" stroke=\"#000\"/>\n",
                x0 + w / 2, title, x0, base, x0 + w, base);
  s += buf;
  const double bw = w / bins;
  for (std::size_t i = 0; i < bins; ++i) {
    const double lo = i * bin_width;
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%.0f\" class=\"tick\">%.0f</text>\n",
                  x0 + i * bw, base + 15, lo);
    s += buf;
    if (counts[i] == 0) continue;
    const double bh = h * static_cast<double>(counts[i]) / static_cast<double>(top);
    std::snprintf(buf, sizeof buf,
                  "<rect class=\"bar\" x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\">"
                  "<title>%.0f-%.0f: %zu</title></rect>\n"
                  "<text x=\"%.1f\" y=\"%.1f\" class=\"count\">%zu</text>\n",
                  x0 + i * bw + 1, base - bh, bw - 2, bh, lo, lo + bin_width, counts[i],
                  x0 + (i + 0.5) * bw, base - bh - 3, counts[i]);
    s += buf;
  }
}

}  // namespace

std::string quality2d_svg(const Quality2D& q, const std::string& title) {
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"980\" height=\"330\" "
      "viewBox=\"0 0 980 330\">\n<style>\n.bar { fill: #4a7ab5; }\n"
      ".subtitle { font: 13px sans-serif; text-anchor: middle; }\n"
      ".tick { font: 10px sans-serif; }\n.count { font: 9px sans-serif; text-anchor: middle; }\n"
      ".title { font: 15px sans-serif; }\n</style>\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"#fff\"/>\n<text x=\"20\" y=\"25\" class=\"title\">";
  for (const char c : title) {
    if (c == '<')
      s += "&lt;";
    else if (c == '>')
      s += "&gt;";
    else if (c == '&')
      s += "&amp;";
    else
      s += c;
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, " — %zu triangles, angles %.2f to %.2f degrees</text>\n",
                q.triangles, q.min_angle, q.max_angle);
  s += buf;
  histogram(s, 30, "smallest angle per triangle (degrees)", q.min_angle_histogram.data(), 12, 5);
  histogram(s, 510, "all angles (degrees)", q.angle_histogram.data(), 18, 10);
  s += "</svg>\n";
  return s;
}

void write_quality2d_svg(const Quality2D& q, const std::string& title, const std::string& path) {
  io::detail::AtomicFile f(path);
  f.write(quality2d_svg(q, title));
  f.commit();
}

}  // namespace delmesh::mesh2d
