// The site's pages as HTML text (site.cpp writes them).
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "objscan/site/site.h"
#include "objscan/site/site_data.h"

namespace objscan::site {

// What every page needs to know about the site being written.
struct PageContext {
  const SiteData& data;
  const SiteOptions& options;
  std::string base_url;            // Redwood downloads
  std::filesystem::path site_dir;  // the final folder (absolute): links to files outside it are relative to it
  std::map<std::string, std::string> slugs;  // category -> file name (without .html); "" = uncategorised
  std::set<std::string> thumbnails;          // ids with thumbs/<id>.png
  std::set<std::string> models;              // ids with models/<id>.js
};

std::string index_page(const PageContext& c);
std::string category_page(const PageContext& c, const std::string& category);
std::string scan_page(const PageContext& c, const SiteScan& s);

}  // namespace objscan::site
