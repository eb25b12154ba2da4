// libFuzzer target: the catalog's import of the Redwood metadata. The first
// byte picks the file the rest becomes (rgbds.json, categories.json,
// meshes.json); the other two hold small valid seeds.
#include <optional>

#include "fuzz_input.h"
#include "objscan/dataset/catalog.h"
#include "objscan/dataset/redwood_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  if (size == 0) return 0;
  static std::optional<dataset::Catalog> catalog;
  if (!catalog) {
    std::filesystem::remove_all(fuzz::scratch() / "catalog");
    catalog.emplace(dataset::Catalog::create(fuzz::scratch() / "catalog"));
  }
  const char* names[] = {"rgbds.json", "categories.json", "meshes.json"};
  const char* seeds[] = {R"(["00001", "00002"])", R"({"chair": ["00001"]})", R"(["00002"])"};
  const auto dir = fuzz::scratch() / "meta";
  std::filesystem::create_directories(dir);
  const int pick = data[0] % 3;
  for (int k = 0; k < 3; ++k) {
    const auto* bytes = k == pick ? data + 1 : reinterpret_cast<const std::uint8_t*>(seeds[k]);
    const std::size_t n = k == pick ? size - 1 : std::char_traits<char>::length(seeds[k]);
    fuzz::write_input(std::string("meta/") + names[k], bytes, n);
  }
  return fuzz::expect_typed_errors([&] { dataset::import_redwood(*catalog, dir); });
}
