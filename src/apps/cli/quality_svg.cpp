#include "apps/cli/quality_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <vector>

#include "io/atomic_file.hpp"

namespace delmesh::cli {

namespace {

void appendf(std::string& s, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& s, const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n > 0) s.append(buf, std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1));
}

/// Text content or attribute value with the five XML specials replaced; other control
/// characters (not allowed in XML 1.0) become '?'.
std::string xml_escape(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += '?';
        else
          out += static_cast<char>(c);
    }
  }
  return out;
}

/// One bar chart: labels and counts per bin.
struct Chart {
  std::string title;
  std::string x_label;
  std::vector<std::string> bin_labels;
  std::vector<std::size_t> counts;
};

/// Tick step 1, 2 or 5 times a power of ten giving at most about five ticks up to `max`.
double tick_step(double max) {
  if (max <= 5) return 1;
  const double raw = max / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// Layout of one chart panel, pixels.
constexpr double kPanelWidth = 560, kPanelHeight = 400;
constexpr double kLeft = 70, kRight = 20, kTop = 50, kBottom = 80;
constexpr double kTitleHeight = 40;

void draw_chart(std::string& s, const Chart& c, double x0, double y0) {
  const double plot_w = kPanelWidth - kLeft - kRight;
  const double plot_h = kPanelHeight - kTop - kBottom;
  const double px = x0 + kLeft, py = y0 + kTop;  // top-left of the plot area
  const double base = py + plot_h;               // y of the x axis
  const std::size_t max_count =
      c.counts.empty() ? 0 : *std::max_element(c.counts.begin(), c.counts.end());
  const double step = tick_step(static_cast<double>(max_count));
  const double top = std::max(step, std::ceil(static_cast<double>(max_count) / step) * step);
  const auto y_of = [&](double v) { return base - plot_h * v / top; };

  appendf(s, "<g class=\"chart\">\n");
  appendf(s, "<text x=\"%.1f\" y=\"%.1f\" class=\"chart-title\">%s</text>\n", x0 + kPanelWidth / 2,
          y0 + 25, xml_escape(c.title).c_str());
  // Horizontal grid lines and y tick labels.
  for (double v = 0; v <= top * (1 + 1e-12); v += step) {
    const double y = y_of(v);
    appendf(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>\n", px, y,
            px + plot_w, y);
    appendf(s, "<text x=\"%.1f\" y=\"%.1f\" class=\"ytick\">%.0f</text>\n", px - 6, y + 4, v);
  }
  // Bars: one per non-empty bin, at least one pixel high so a single tet shows.
  const std::size_t n = c.counts.size();
  const double slot = n ? plot_w / static_cast<double>(n) : plot_w;
  const double bar_w = slot * 0.8;
  for (std::size_t i = 0; i < n; ++i) {
    const double cx = px + slot * (static_cast<double>(i) + 0.5);
    if (c.counts[i] > 0) {
      const double y = std::min(y_of(static_cast<double>(c.counts[i])), base - 1);
      appendf(s,
              "<rect class=\"bar\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\">"
              "<title>%s: %zu</title></rect>\n",
              cx - bar_w / 2, y, bar_w, base - y, xml_escape(c.bin_labels[i]).c_str(), c.counts[i]);
      appendf(s, "<text x=\"%.2f\" y=\"%.2f\" class=\"count\">%zu</text>\n", cx, y - 3,
              c.counts[i]);
    }
    // Bin label under the axis, rotated so long labels do not overlap.
    appendf(s,
            "<text x=\"%.2f\" y=\"%.2f\" class=\"xtick\" transform=\"rotate(-45 %.2f %.2f)\">"
            "%s</text>\n",
            cx + 3, base + 14, cx + 3, base + 14, xml_escape(c.bin_labels[i]).c_str());
  }
  // Axes and their labels.
  appendf(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", px, base,
          px + plot_w, base);
  appendf(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", px, py, px,
          base);
  appendf(s, "<text x=\"%.1f\" y=\"%.1f\" class=\"xlabel\">%s</text>\n", px + plot_w / 2,
          y0 + kPanelHeight - 12, xml_escape(c.x_label).c_str());
  appendf(s,
          "<text x=\"%.1f\" y=\"%.1f\" class=\"ylabel\" transform=\"rotate(-90 %.1f %.1f)\">"
          "tetrahedra</text>\n",
          x0 + 18, py + plot_h / 2, x0 + 18, py + plot_h / 2);
  s += "</g>\n";
}

Chart angle_chart(const QualityReport& r) {
  Chart c;
  c.title = "Smallest dihedral angle per tet";
  c.x_label = "degrees (5-degree bins)";
  // A smallest dihedral angle is at most 70.53 degrees: bins up to [70, 75) unless a
  // degenerate tet landed further up.
  int last = 14;
  for (int i = QualityReport::kAngleBins - 1; i > last; --i)
    if (r.min_dihedral_histogram[i]) {
      last = i;
      break;
    }
  for (int i = 0; i <= last; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%d-%d", 5 * i, 5 * i + 5);
    c.bin_labels.emplace_back(buf);
    c.counts.push_back(r.min_dihedral_histogram[i]);
  }
  return c;
}

Chart radius_edge_chart(const QualityReport& r) {
  Chart c;
  c.title = "Radius-edge ratio";
  c.x_label = "circumradius / shortest edge";
  const auto& ub = QualityReport::kRadiusEdgeBounds;
  const std::size_t n = r.radius_edge_histogram.size();
  for (std::size_t i = 0; i < n; ++i) {
    char buf[32];
    if (i == 0)
      std::snprintf(buf, sizeof buf, "<%g", ub[0]);
    else if (i == n - 1)
      std::snprintf(buf, sizeof buf, ">=%g", ub[i - 1]);
    else
      std::snprintf(buf, sizeof buf, "%g-%g", ub[i - 1], ub[i]);
    c.bin_labels.emplace_back(buf);
    c.counts.push_back(r.radius_edge_histogram[i]);
  }
  return c;
}

}  // namespace

std::string quality_svg(const QualityReport& r, const std::string& title) {
  const double width = 2 * kPanelWidth, height = kTitleHeight + kPanelHeight + 30;
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  appendf(s,
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
          "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n",
          width, height, width, height);
  appendf(s, "<title>%s</title>\n", xml_escape(title).c_str());
  s += "<style>\n"
       ".bar { fill: #4a7ab5; }\n"
       ".axis { stroke: #000; stroke-width: 1; }\n"
       ".grid { stroke: #ddd; stroke-width: 1; }\n"
       ".title { font-size: 18px; font-weight: bold; text-anchor: middle; }\n"
       ".subtitle { font-size: 12px; text-anchor: middle; fill: #444; }\n"
       ".chart-title { font-size: 15px; text-anchor: middle; }\n"
       ".count { font-size: 10px; text-anchor: middle; }\n"
       ".xtick { font-size: 10px; text-anchor: end; }\n"
       ".ytick { font-size: 10px; text-anchor: end; }\n"
       ".xlabel, .ylabel { font-size: 12px; text-anchor: middle; }\n"
       "</style>\n";
  appendf(s, "<rect x=\"0\" y=\"0\" width=\"%.0f\" height=\"%.0f\" fill=\"#fff\"/>\n", width,
          height);
  appendf(s, "<text x=\"%.1f\" y=\"24\" class=\"title\">%s</text>\n", width / 2,
          xml_escape(title).c_str());
  appendf(s,
          "<text x=\"%.1f\" y=\"%.1f\" class=\"subtitle\">%zu tetrahedra; smallest dihedral "
          "%.3g deg (1st percentile %.3g), %zu tets below 10 deg; largest radius-edge %.4g"
          "</text>\n",
          width / 2, height - 10, r.num_tets, r.min_dihedral, r.min_dihedral_p1,
          r.num_min_dihedral_below[1], r.max_radius_edge);
  draw_chart(s, angle_chart(r), 0, kTitleHeight);
  draw_chart(s, radius_edge_chart(r), kPanelWidth, kTitleHeight);
  s += "</svg>\n";
  return s;
}

void write_quality_svg(const QualityReport& report, const std::string& title,
                       const std::string& path) {
  io::detail::AtomicFile file(path);
  file.write(quality_svg(report, title));
  file.commit();
}

}  // namespace delmesh::cli
