#include "harness/html_page.hpp"

#include "harness/escape.hpp"

namespace pta::harness {

std::string html_page_start(std::string_view title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title) +
         "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}table.numbers td{text-align:right}"
         "table.numbers td:first-child{text-align:left}.pass{color:#070}.fail{color:#b00;font-weight:bold}"
         ".skip{color:#777}.yes{color:#070;font-weight:bold}</style></head><body>\n";
}

} // namespace pta::harness
