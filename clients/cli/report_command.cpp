#include "report_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

#include "benchmark_files.h"

namespace graft::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Metric {
  const char* key;    // in results_percent, without ",none"
  const char* label;  // on the chart
  double paper;       // the paper's GraFT with Qwen2.5-VL-7B, realistic perception
};

// VSI-Bench: Table "Comparison on the full VSI-Bench", GraFT (Qwen2.5-VL-7B).
// ScanQA: Table "The egocentric module on ScanQA" (k = 2 frames), GraFT.
// A negative paper value: not reported.
const std::vector<Metric>& metrics_of(const std::string& benchmark) {
  static const std::vector<Metric> vsibench = {
      {"object_counting_mra", "Obj. Count", 44.6},       {"object_abs_distance_mra", "Abs. Dist.", 42.3},
      {"object_size_estimation_mra", "Obj. Size", 67.5}, {"room_size_estimation_mra", "Room Size", 83.4},
      {"object_rel_distance_accuracy", "Rel. Dist.", 43.4}, {"object_rel_direction_accuracy", "Rel. Dir.", 42.8},
      {"route_planning_accuracy", "Route Plan", 28.9},    {"obj_appearance_order_accuracy", "App. Order", 46.8},
      {"vsibench_overall", "Overall", 50.0}};
  static const std::vector<Metric> scanqa = {
      {"Top1 (EM)", "Top1 EM", -1}, {"EM-R", "EM-R", -1}, {"Top1 (F-value)", "F-value", -1},
      {"BLEU-1", "BLEU-1", 34.2}, {"BLEU-4", "BLEU-4", 9.8},
      {"METEOR", "METEOR", 21.7}, {"ROUGE-L", "ROUGE-L", 38.0}, {"CIDEr", "CIDEr", 73.6}};
  return benchmark == "scanqa" ? scanqa : vsibench;
}

struct Run {
  std::string label;
  std::string scoring;  // "vsibench v1"; older results.json files do not say
  std::map<std::string, double> percent;  // metric key -> value
};

Run read_run(const std::string& given, std::string& benchmark) {
  fs::path path = given;
  if (fs::is_directory(path)) path /= "results.json";
  const auto records = read_records(path.string());
  if (records.size() != 1 || !records[0].is_object() || !records[0].contains("results_percent")) {
    throw std::runtime_error(path.string() + ": not a results.json of graft eval (no results_percent)");
  }
  const json& doc = records[0];
  const json& by_benchmark = doc["results_percent"];
  if (!by_benchmark.is_object() || by_benchmark.size() != 1) {
    throw std::runtime_error(path.string() + ": results_percent must hold one benchmark");
  }
  const std::string name = by_benchmark.begin().key();
  if (!benchmark.empty() && benchmark != name) {
    throw std::runtime_error(path.string() + ": a " + name + " run among " + benchmark + " runs");
  }
  benchmark = name;
  Run run;
  const json config = doc.value("config", json::object());
  run.label = path.parent_path().filename().string();
  if (run.label.empty()) run.label = path.stem().string();
  const json scoring = doc.value("scoring", json::object());
  run.scoring = scoring.contains("name") ? scoring.value("name", std::string()) + " v" +
                                               std::to_string(scoring.value("version", 0))
                                         : "unrecorded";
  run.label += " (" + config.value("backbone", std::string("?")) + ", " + config.value("method", std::string("?"));
  // Ground-truth and realistic-perception runs side by side, as the paper's tables.
  if (config.contains("perception")) run.label += ", " + config.value("perception", std::string("?"));
  run.label += "; scoring " + run.scoring + ")";
  for (const auto& [key, value] : by_benchmark.begin()->items()) {
    const std::string bare = key.substr(0, key.rfind(",none"));
    if (value.is_number()) run.percent[bare] = value.get<double>();
  }
  return run;
}

struct Series {
  std::string label;
  std::vector<std::optional<double>> values;  // per shown metric
};

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148}};
const cv::Scalar kReference(150, 150, 150);

std::string svg_color(const cv::Scalar& bgr) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", static_cast<int>(bgr[2]), static_cast<int>(bgr[1]),
                static_cast<int>(bgr[0]));
  return buffer;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// The chart's geometry, shared by the PNG and the SVG so they match.
struct Layout {
  int width, height = 520, left = 60, top = 30, plot_height = 360;
  double top_value;
  size_t groups, bars;
  int group_width() const { return static_cast<int>((width - left - 20) / groups); }
  int bar_width() const { return std::max(2, static_cast<int>((group_width() - 12) / bars)); }
  int x(size_t group, size_t bar) const { return left + static_cast<int>(group) * group_width() + 6 + static_cast<int>(bar) * bar_width(); }
  int y(double value) const { return top + plot_height - static_cast<int>(plot_height * value / top_value); }
  int base() const { return top + plot_height; }
};

cv::Scalar color_of(size_t series, size_t count) {
  return series + 1 == count ? kReference : kPalette[series % (sizeof kPalette / sizeof kPalette[0])];
}

void write_png(const fs::path& path, const Layout& l, const std::vector<const Metric*>& shown,
               const std::vector<Series>& series) {
  cv::Mat image(l.height, l.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int tick = 0; tick <= 4; ++tick) {
    const double value = l.top_value * tick / 4;
    cv::line(image, {l.left, l.y(value)}, {l.width - 20, l.y(value)}, cv::Scalar(225, 225, 225), 1);
    cv::putText(image, std::to_string(static_cast<int>(value)), {8, l.y(value) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  }
  for (size_t g = 0; g < shown.size(); ++g) {
    for (size_t s = 0; s < series.size(); ++s) {
      if (!series[s].values[g]) continue;
      cv::rectangle(image, {l.x(g, s), l.y(*series[s].values[g])}, {l.x(g, s) + l.bar_width() - 2, l.base()},
                    color_of(s, series.size()), cv::FILLED);
    }
    cv::putText(image, shown[g]->label, {l.x(g, 0), l.base() + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (size_t s = 0; s < series.size(); ++s) {
    const int y = l.base() + 40 + static_cast<int>(s) * 18;
    cv::rectangle(image, {l.left, y - 10}, {l.left + 12, y}, color_of(s, series.size()), cv::FILLED);
    cv::putText(image, series[s].label, {l.left + 18, y}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  if (!cv::imwrite(path.string(), image)) throw std::runtime_error("cannot write '" + path.string() + "'");
}

std::string svg(const Layout& l, const std::vector<const Metric*>& shown, const std::vector<Series>& series) {
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(l.width) + "\" height=\"" +
                    std::to_string(l.height) + "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int tick = 0; tick <= 4; ++tick) {
    const double value = l.top_value * tick / 4;
    const std::string y = std::to_string(l.y(value));
    out += "<line x1=\"" + std::to_string(l.left) + "\" x2=\"" + std::to_string(l.width - 20) + "\" y1=\"" + y +
           "\" y2=\"" + y + "\" stroke=\"#e1e1e1\"/>\n";
    out += "<text x=\"8\" y=\"" + std::to_string(l.y(value) + 4) + "\">" + std::to_string(static_cast<int>(value)) +
           "</text>\n";
  }
  char number[32];
  for (size_t g = 0; g < shown.size(); ++g) {
    for (size_t s = 0; s < series.size(); ++s) {
      if (!series[s].values[g]) continue;
      const int top = l.y(*series[s].values[g]);
      std::snprintf(number, sizeof number, "%.1f", *series[s].values[g]);
      out += "<rect x=\"" + std::to_string(l.x(g, s)) + "\" y=\"" + std::to_string(top) + "\" width=\"" +
             std::to_string(l.bar_width() - 2) + "\" height=\"" + std::to_string(l.base() - top) + "\" fill=\"" +
             svg_color(color_of(s, series.size())) + "\"><title>" + escaped(series[s].label) + ": " + number +
             "</title></rect>\n";
    }
    out += "<text x=\"" + std::to_string(l.x(g, 0)) + "\" y=\"" + std::to_string(l.base() + 16) + "\">" +
           escaped(shown[g]->label) + "</text>\n";
  }
  for (size_t s = 0; s < series.size(); ++s) {
    const int y = l.base() + 40 + static_cast<int>(s) * 18;
    out += "<rect x=\"" + std::to_string(l.left) + "\" y=\"" + std::to_string(y - 10) +
           "\" width=\"12\" height=\"10\" fill=\"" + svg_color(color_of(s, series.size())) + "\"/>\n";
    out += "<text x=\"" + std::to_string(l.left + 18) + "\" y=\"" + std::to_string(y) + "\">" +
           escaped(series[s].label) + "</text>\n";
  }
  return out + "</svg>\n";
}

std::string markdown(const std::vector<const Metric*>& shown, const std::vector<Series>& series) {
  std::string out = "| run |";
  for (const Metric* m : shown) out += std::string(" ") + m->label + " |";
  out += "\n| --- |";
  for (size_t i = 0; i < shown.size(); ++i) out += " ---: |";
  out += "\n";
  char number[32];
  for (const Series& s : series) {
    out += "| " + s.label + " |";
    for (const auto& v : s.values) {
      std::snprintf(number, sizeof number, " %.1f |", v.value_or(0));
      out += v ? number : " - |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace

int run_report(const Options& o) {
  if (o.positional.empty()) usage_error("report needs at least one results.json (or its folder)");
  std::string benchmark;
  std::vector<Run> runs;
  for (const std::string& path : o.positional) runs.push_back(read_run(path, benchmark));
  // Numbers scored by different rules are not comparable: say so or refuse.
  std::map<std::string, std::string> rules;  // scoring -> first run with it
  for (const Run& run : runs) rules.emplace(run.scoring, run.label);
  if (rules.size() > 1 && !o.mixed_scoring) {
    std::string named;
    for (const auto& [rule, label] : rules) named += (named.empty() ? "" : "; ") + rule + " (" + label + ")";
    throw std::runtime_error("the runs were scored by different rules: " + named +
                             "; rescore them under one (graft score --scoring NAME) or pass --mixed-scoring");
  }

  // The metrics some run reports, in the benchmark's table order.
  std::vector<const Metric*> shown;
  for (const Metric& m : metrics_of(benchmark)) {
    if (std::any_of(runs.begin(), runs.end(), [&](const Run& r) { return r.percent.count(m.key) > 0; })) {
      shown.push_back(&m);
    }
  }
  if (shown.empty()) throw std::runtime_error("the runs report no " + benchmark + " task");
  std::vector<Series> series;
  double top_value = 100;
  for (const Run& run : runs) {
    Series s{run.label, {}};
    for (const Metric* m : shown) {
      const auto it = run.percent.find(m->key);
      s.values.push_back(it == run.percent.end() ? std::nullopt : std::optional<double>(it->second));
      if (it != run.percent.end()) top_value = std::max(top_value, it->second);
    }
    series.push_back(std::move(s));
  }
  Series paper{"paper: GraFT, Qwen2.5-VL-7B (published)", {}};
  for (const Metric* m : shown) {
    paper.values.push_back(m->paper >= 0 ? std::optional<double>(m->paper) : std::nullopt);
  }
  series.push_back(std::move(paper));

  const Layout layout{std::max(640, 80 + static_cast<int>(shown.size() * (series.size() * 18 + 40))),
                      30 + 360 + 50 + static_cast<int>(series.size()) * 18, 60, 30, 360, top_value, shown.size(),
                      series.size()};
  const std::string prefix = o.output.empty() ? "report" : o.output;
  write_png(prefix + ".png", layout, shown, series);
  std::ofstream(prefix + ".svg") << svg(layout, shown, series);
  std::string table = markdown(shown, series);
  if (rules.size() > 1) {
    table += "\nNote: these runs were scored by different rules (";
    for (auto it = rules.begin(); it != rules.end(); ++it) table += (it == rules.begin() ? "" : ", ") + it->first;
    table += "); their numbers are not comparable.\n";
  } else {
    table += "\nScoring: " + rules.begin()->first + ".\n";
  }
  std::ofstream(prefix + ".md") << table;
  std::cout << table;
  std::cerr << "report written to " << prefix << ".png, " << prefix << ".svg and " << prefix << ".md\n";
  return 0;
}

}  // namespace graft::cli
