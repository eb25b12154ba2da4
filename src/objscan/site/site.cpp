#include "objscan/site/site.h"

#include <chrono>
#include <fstream>

#include <fmt/format.h>
#include <unistd.h>

#include "objscan/core/error.h"
#include "objscan/dataset/download.h"
#include "objscan/site/assets.h"
#include "objscan/site/html.h"
#include "objscan/site/pages.h"

namespace objscan::site {

namespace fs = std::filesystem;

void SiteOptions::check() const {
  require(!output.empty(), "the site's output folder is not set (-o DIR)");
  require(gallery <= 100000, "site gallery must be at most 100000, got {}", gallery);
  require(chart_categories >= 1 && chart_categories <= 400, "site chart_categories must be in [1, 400], got {}",
          chart_categories);
  web_mesh.check();
}

namespace {

// Writes files under the temporary site folder, counting them.
class Writer {
 public:
  explicit Writer(fs::path root) : root_(std::move(root)) {}
  const fs::path& root() const { return root_; }
  std::uintmax_t write(const fs::path& rel, std::string_view text) {
    std::ofstream out(root_ / rel, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw_for_file<IoError>((root_ / rel).string(), "cannot write");
    count(text.size());
    return text.size();
  }
  std::uintmax_t copy(const fs::path& from, const fs::path& rel) {
    std::error_code ec;
    fs::copy_file(from, root_ / rel, fs::copy_options::overwrite_existing, ec);
    if (ec) throw_for_file<IoError>(from.string(), "cannot copy into the site: {}", ec.message());
    const std::uintmax_t n = fs::file_size(root_ / rel);
    count(n);
    return n;
  }
  void count(std::uintmax_t bytes) {
    ++files_;
    bytes_ += bytes;
  }
  std::size_t files() const { return files_; }
  std::uintmax_t bytes() const { return bytes_; }

 private:
  fs::path root_;
  std::size_t files_ = 0;
  std::uintmax_t bytes_ = 0;
};

// three.js from Debian's libjs-three, with its copyright file; returns the bytes of the three scripts.
std::uintmax_t copy_three(Writer& w, const SiteOptions& o) {
  const fs::path files[3] = {o.three_dir / "three.min.js", o.three_dir / "examples/js/loaders/PLYLoader.js",
                             o.three_dir / "examples/js/controls/OrbitControls.js"};
  std::error_code ec;
  for (const fs::path& f : files)
    if (!fs::is_regular_file(f, ec))
      throw_for_file<IoError>(f.string(), "missing: the viewer needs three.js (Debian: apt-get install libjs-three)");
  if (!fs::is_regular_file(o.three_licence, ec))
    throw_for_file<IoError>(o.three_licence.string(), "missing: three.js's copyright file must travel with it");
  std::uintmax_t bytes = 0;
  bytes += w.copy(files[0], "assets/three/three.min.js");
  bytes += w.copy(files[1], "assets/three/PLYLoader.js");
  bytes += w.copy(files[2], "assets/three/OrbitControls.js");
  w.copy(o.three_licence, "assets/three/LICENSE.txt");
  return bytes;
}

// Slugs of the categories, unique (slug() appends a hash where it changes a name).
std::map<std::string, std::string> category_slugs(const SiteData& d) {
  std::map<std::string, std::string> out;
  for (const auto& entry : d.by_category) out[entry.first] = entry.first.empty() ? "_uncategorised" : slug(entry.first);
  return out;
}

// The object region the inspection measured and its thumbnail shows (none: the whole mesh).
inspect::Region region_of(const nlohmann::json& inspection) {
  inspect::Region r;
  if (!inspection.is_object() || !inspection.contains("region")) return r;
  try {
    const nlohmann::json& j = inspection["region"];
    r.centre = Eigen::Vector3f(j["centre"][0].get<float>(), j["centre"][1].get<float>(), j["centre"][2].get<float>());
    r.radius_m = j["radius_m"].get<float>();
  } catch (const nlohmann::json::exception&) {
    return inspect::Region{};
  }
  return r;
}

// Replaces `final_dir` by `tmp`: the old site moved aside, the new renamed in, the old removed.
void promote(const fs::path& tmp, const fs::path& final_dir) {
  std::error_code ec;
  const fs::path old = final_dir.string() + ".old-" + std::to_string(::getpid());
  if (fs::exists(final_dir, ec)) {
    fs::rename(final_dir, old, ec);
    if (ec) throw_for_file<IoError>(final_dir.string(), "cannot move the previous site aside: {}", ec.message());
  }
  fs::rename(tmp, final_dir, ec);
  if (ec) throw_for_file<IoError>(final_dir.string(), "cannot rename the new site into place: {}", ec.message());
  fs::remove_all(old, ec);
}

// Removes the temporary folder unless released.
struct TempFolder {
  fs::path path;
  bool keep = false;
  ~TempFolder() {
    std::error_code ec;
    if (!keep) fs::remove_all(path, ec);
  }
};

}  // namespace

SiteSummary generate_site(dataset::Catalog& catalog, const SiteOptions& o) {
  o.check();
  const auto t0 = std::chrono::steady_clock::now();
  const SiteData data = gather(catalog, o.run);
  std::error_code ec;
  const fs::path final_dir = fs::absolute(o.output, ec);
  TempFolder tmp{final_dir.string() + ".tmp-" + std::to_string(::getpid())};
  fs::remove_all(tmp.path, ec);
  for (const char* sub : {"", "categories", "scans", "thumbs", "models", "assets/three"}) {
    fs::create_directories(tmp.path / sub, ec);
    if (ec) throw_for_file<IoError>((tmp.path / sub).string(), "cannot create: {}", ec.message());
  }
  Writer w(tmp.path);
  SiteSummary sum;
  const std::uintmax_t three = copy_three(w, o);
  const std::uintmax_t viewer = w.write("assets/viewer.js", viewer_js());
  w.write("style.css", style_css());

  PageContext c{
      data, o, o.base_url.empty() ? std::string(dataset::kRedwoodBaseUrl) : o.base_url, final_dir, category_slugs(data),
      {},   {}};
  std::map<std::string, std::uintmax_t> model_bytes, thumb_bytes;
  for (const SiteScan& s : data.scans) {
    if (!s.thumbnail.empty()) {
      thumb_bytes[s.scan.id] = w.copy(s.thumbnail, "thumbs/" + file_name(s.scan.id) + ".png");
      c.thumbnails.insert(s.scan.id);
    }
    if (o.models && !s.mesh.empty()) {
      const std::string name = file_name(s.scan.id);
      const WebMesh m =
          write_web_mesh(s.mesh, region_of(s.inspection), s.scan.id, tmp.path / "models" / (name + ".ply"),
                         tmp.path / "models" / (name + ".js"), o.web_mesh);
      w.count(m.ply_bytes);
      w.count(m.script_bytes);
      model_bytes[s.scan.id] = m.script_bytes;
      c.models.insert(s.scan.id);
    }
  }
  sum.thumbnails = c.thumbnails.size();
  sum.models = c.models.size();
  for (const auto& [category, indices] : data.by_category) {
    w.write(fs::path("categories") / (c.slugs.at(category) + ".html"), category_page(c, category));
    ++sum.categories;
  }
  for (const SiteScan& s : data.scans) {
    const std::uintmax_t page_bytes = w.write(fs::path("scans") / (file_name(s.scan.id) + ".html"), scan_page(c, s));
    ++sum.scans;
    if (c.models.count(s.scan.id))
      sum.largest_viewer_download = std::max(
          sum.largest_viewer_download, page_bytes + thumb_bytes[s.scan.id] + model_bytes[s.scan.id] + viewer + three);
  }
  sum.index_bytes = w.write("index.html", index_page(c));
  promote(tmp.path, final_dir);
  tmp.keep = true;
  sum.files = w.files();
  sum.bytes = w.bytes();
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace objscan::site
