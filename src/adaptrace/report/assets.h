#pragma once
// The files under report/assets/, compiled in: the build turns each into a generated .cpp
// holding its bytes (cmake/embed_asset.cmake), so the reports stay self-contained pages
// while their CSS and JavaScript are edited as real files.

#include <string_view>

namespace adaptrace::assets {

extern const std::string_view kReportCss;   // assets/report.css: the compare page's style
extern const std::string_view kReportJs;    // assets/report.js: its compare view and sorting
extern const std::string_view kGalleryCss;  // assets/gallery.css: the figures gallery's cards

}  // namespace adaptrace::assets
