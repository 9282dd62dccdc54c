#pragma once
// index.html of a comparison: one self-contained page with the captioned image grid, the
// heatmaps, the results table, SVG plots of error against time and against rays, and a
// wipe / toggle / zoom view of any two images. Its CSS and JavaScript are assets/report.css
// and assets/report.js, embedded at build time (assets.h).

#include <adaptrace/report/compare_report.h>

#include <string>

namespace adaptrace {

std::string CompareReportHtml(const CompareReport& report);

}  // namespace adaptrace
