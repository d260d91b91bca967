# What every page and file the harness writes for people and CI servers is made of, knowing nothing of scenarios or
# runs: text escaped for HTML, XML and CSV (and the rule for a name that becomes a folder), numbers rounded to their
# meaning, the one page style, plots drawn in the browser by uPlot from JSON data (plot.hpp, plot.js), and JUnit XML.
add_library(pta_report escape.cpp readable.cpp plot.cpp html_page.cpp junit.cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
target_include_directories(pta_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pta_report PUBLIC nlohmann_json::nlohmann_json PRIVATE pta_files fmt::fmt)
# What every page inlines to draw its plots (html_page.cpp): uPlot and plot.js.
include(${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
pta_embed_text(${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp NAMESPACE pta::harness::page_assets
               uplot_js ${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.iife.min.js
               uplot_css ${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.min.css
               plot_js ${CMAKE_CURRENT_SOURCE_DIR}/plot.js)
