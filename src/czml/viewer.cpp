// The offline viewer beside a scene.czml (czml.hpp): the page, the textures and CesiumJS's build.
#include <unistd.h>

#include <cstdlib>
#include <system_error>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/read_file.hpp"
#include "lnss/czml/czml.hpp"

namespace lnss::czml {
namespace fs = std::filesystem;

namespace {

bool hasPage(const fs::path& web) { return fs::exists(web / "viewer" / "index.html") && fs::exists(web / "viewer" / "viewer.js"); }

// Copies `src` to `dst` through a temporary name and a rename (nothing half-written).
void copyAtomically(const fs::path& src, const fs::path& dst, const std::string& what) {
  writeFileAtomically(dst, readFileText(src, what));
}

// Cesium's build, file by file: a hard link where the file system allows (no space used; the
// folder stays self-contained when moved), else a copy. index.js / index.cjs (the ES-module and
// CommonJS bundles, 8 MB) are left out: the page loads the IIFE build, Cesium.js.
void linkOrCopyTree(const fs::path& src, const fs::path& dst) {
  fs::create_directories(dst);
  for (auto it = fs::recursive_directory_iterator(src); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path rel = fs::relative(it->path(), src);
    if (it.depth() == 0 && (rel == "index.js" || rel == "index.cjs")) continue;
    const fs::path to = dst / rel;
    if (it->is_directory()) {
      fs::create_directories(to);
      continue;
    }
    std::error_code ec;
    fs::create_hard_link(it->path(), to, ec);
    if (ec) fs::copy_file(it->path(), to, fs::copy_options::overwrite_existing);
  }
}

}  // namespace

ViewerAssets findViewerAssets(const fs::path& source_dir) {
  std::vector<fs::path> tried;
  if (const char* env = std::getenv("LNSS_WEB_DIR")) tried.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(exe.parent_path() / ".." / ".." / "web");
  tried.push_back(source_dir / "web");
  for (const fs::path& web : tried)
    if (hasPage(web)) {
      ViewerAssets a{fs::weakly_canonical(web / "viewer"), {}};
      const fs::path cesium = web / "node_modules" / "cesium" / "Build" / "Cesium";
      if (fs::exists(cesium / "Cesium.js")) a.cesium_dir = fs::weakly_canonical(cesium);
      return a;
    }
  std::string list;
  for (const fs::path& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  throw Error("the viewer page (web/viewer/index.html) was not found; tried " + list + " (set LNSS_WEB_DIR)");
}

bool writeViewer(const fs::path& dir, const ViewerAssets& assets, const ViewerTextures& textures, bool require_cesium) {
  if (assets.cesium_dir.empty() && require_cesium)
    throw Error("CesiumJS's build is missing (web/node_modules/cesium/Build/Cesium): run `npm ci --prefix web` "
                "(bash scripts/setup.sh deps does it)");
  fs::create_directories(dir);
  copyAtomically(assets.page_dir / "index.html", dir / "index.html", "the viewer page");
  copyAtomically(assets.page_dir / "viewer.js", dir / "viewer.js", "the viewer script");
  copyAtomically(textures.moon, dir / "moon.jpg", "a lunar texture map (JPEG)");
  copyAtomically(textures.earth, dir / "earth.jpg", "an Earth texture map (JPEG)");
  if (assets.cesium_dir.empty()) return false;
  // Into a temporary folder, then renamed over any previous copy.
  const fs::path tmp = dir / ("Cesium.tmp-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  try {
    linkOrCopyTree(assets.cesium_dir, tmp);
    fs::remove_all(dir / "Cesium");
    fs::rename(tmp, dir / "Cesium");
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return true;
}

}  // namespace lnss::czml
