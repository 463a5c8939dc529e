#include "scene/scene_files.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "core/input_error.h"
#include "core/input_file.h"

namespace nr {
namespace fs = std::filesystem;

namespace {

struct MeshCount {
  long faces = 0, vertices = 0;
};

// Nested includes deeper than this are refused (MuJoCo itself refuses an include cycle).
constexpr int kMaxIncludeDepth = 16;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

long countNumbers(const std::string& text) {
  std::istringstream in(text);
  long n = 0;
  for (std::string word; in >> word;) ++n;
  return n;
}

MeshCount stlCount(const std::string& bytes) {
  MeshCount c;
  // Binary: an 80-byte header, the face count, 50 bytes a face; else ASCII ("solid ...").
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {
      c.faces = n;
      c.vertices = 3L * n;
      return c;
    }
  }
  for (size_t at = bytes.find("facet"); at != std::string::npos; at = bytes.find("facet", at + 5))
    if (at == 0 || bytes.compare(at - 3, 3, "end") != 0) ++c.faces;
  c.vertices = 3 * c.faces;
  return c;
}

// As MuJoCo's OBJ reader (tinyobjloader) reads them: leading blanks skipped, a keyword ended by a
// space or a tab.
MeshCount objCount(const std::string& bytes) {
  MeshCount c;
  std::istringstream in(bytes);
  for (std::string line; std::getline(in, line);) {
    const size_t at = line.find_first_not_of(" \t");
    if (at == std::string::npos || at + 1 >= line.size()) continue;
    const char key = line[at], after = line[at + 1];
    if (after != ' ' && after != '\t') continue;
    if (key == 'v') ++c.vertices;
    // A polygon of k corners is k - 2 triangles.
    if (key == 'f') c.faces += std::max(1L, countNumbers(line.substr(at + 2)) - 2);
  }
  return c;
}

MeshCount mshCount(const std::string& bytes) {
  MeshCount c;
  int32_t head[4] = {0, 0, 0, 0};  // vertices, normals, texture coordinates, faces
  if (bytes.size() >= sizeof(head)) std::memcpy(head, bytes.data(), sizeof(head));
  c.vertices = std::max(0, head[0]);
  c.faces = std::max(0, head[3]);
  return c;
}

// The value of attribute `name` in an element's attribute text ("" when it has none).
std::string attribute(const std::string& attrs, const std::string& name) {
  for (size_t at = attrs.find(name); at != std::string::npos; at = attrs.find(name, at + 1)) {
    if (at > 0 && !std::isspace(static_cast<unsigned char>(attrs[at - 1]))) continue;
    size_t i = at + name.size();
    while (i < attrs.size() && std::isspace(static_cast<unsigned char>(attrs[i]))) ++i;
    if (i >= attrs.size() || attrs[i] != '=') continue;
    ++i;
    while (i < attrs.size() && std::isspace(static_cast<unsigned char>(attrs[i]))) ++i;
    if (i >= attrs.size() || (attrs[i] != '"' && attrs[i] != '\'')) continue;
    const size_t end = attrs.find(attrs[i], i + 1);
    if (end == std::string::npos) return "";
    return attrs.substr(i + 1, end - i - 1);
  }
  return "";
}

// Each element of the MJCF text named one of `tags`: its name and its attribute text.
std::vector<std::pair<std::string, std::string>> elements(const std::string& text,
                                                          const std::set<std::string>& tags) {
  std::vector<std::pair<std::string, std::string>> out;
  for (size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    size_t i = at + 1;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    size_t j = i;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_'))
      ++j;
    const std::string tag = text.substr(i, j - i);
    if (!tags.count(tag)) continue;
    const size_t end = text.find('>', j);
    if (end == std::string::npos) break;
    out.emplace_back(tag, text.substr(j, end - j));
  }
  return out;
}

// An element of the scene, in document order across its includes, with the file it is in.
struct SceneElement {
  std::string file, tag, attrs;
};

class SceneFileScan {
 public:
  explicit SceneFileScan(const std::string& main) : dir_(fs::path(main).parent_path()) {}
  // Every element of interest of `file` and what it includes, in document order.
  void collect(const std::string& file, int depth);
  // The files they name, as MuJoCo resolves them once the whole scene is read.
  void check();

 private:
  std::string resolve(const std::string& dir_attr, const std::string& file) const {
    fs::path p(file);
    if (p.is_absolute()) return p.string();
    const fs::path d(dir_attr);
    return ((d.is_absolute() ? d : dir_ / d) / p).lexically_normal().string();
  }
  // MuJoCo 2.2.2 puts the main file's folder before an include's name even when it is absolute
  // ("<dir>//abs/x.xml", which is "<dir>/abs/x.xml").
  std::string resolveInclude(const std::string& file) const {
    if (dir_.empty()) return fs::path(file).lexically_normal().string();
    return fs::path(dir_.string() + "/" + file).lexically_normal().string();
  }
  void requireFile(const std::string& in, const std::string& element, const std::string& path);
  void addMesh(const std::string& in, const std::string& attrs);
  void checkTotals(const std::string& in, const std::string& element) const;
  fs::path dir_;
  std::vector<SceneElement> elements_;
  std::string meshdir_, texturedir_;
  MeshCount total_;
};

void SceneFileScan::requireFile(const std::string& in, const std::string& element,
                                const std::string& path) {
  const std::string why = inputFileProblem(path);
  if (!why.empty()) throw InputError(in, element, path + " " + why);
}

void SceneFileScan::checkTotals(const std::string& in, const std::string& element) const {
  if (total_.faces > kMaxSceneMeshFaces)
    throw InputError(
        in, element,
        "the scene's meshes have " + std::to_string(total_.faces) +
            " faces so far; a scene may have at most " + std::to_string(kMaxSceneMeshFaces) +
            " in all (MuJoCo's convex hulls of larger meshes take seconds to minutes)");
  if (total_.vertices > kMaxSceneMeshVertices)
    throw InputError(in, element,
                     "the scene's meshes have " + std::to_string(total_.vertices) +
                         " vertices so far; a scene may have at most " +
                         std::to_string(kMaxSceneMeshVertices) + " in all");
}

void SceneFileScan::addMesh(const std::string& in, const std::string& attrs) {
  const std::string file = attribute(attrs, "file");
  const std::string element = "mesh " + (file.empty() ? attribute(attrs, "name") : file);
  MeshCount c;
  if (!file.empty()) {
    const std::string path = resolve(meshdir_, file);
    requireFile(in, element, path);
    const std::string bytes = readInputFile(path);
    const std::string ext = lower(fs::path(file).extension().string());
    c = ext == ".stl" ? stlCount(bytes) : ext == ".obj" ? objCount(bytes) : mshCount(bytes);
  }
  c.vertices += countNumbers(attribute(attrs, "vertex")) / 3;
  c.faces += countNumbers(attribute(attrs, "face")) / 3;
  total_.faces += c.faces;
  total_.vertices += c.vertices;
  checkTotals(in, element);
}

void SceneFileScan::collect(const std::string& file, int depth) {
  if (depth > kMaxIncludeDepth)
    throw InputError(file, "include",
                     "includes nest deeper than " + std::to_string(kMaxIncludeDepth));
  std::string text = readInputFile(file);
  // Comments hold no elements.
  for (size_t a = text.find("<!--"); a != std::string::npos; a = text.find("<!--", a)) {
    const size_t b = text.find("-->", a);
    text.erase(a, b == std::string::npos ? std::string::npos : b + 3 - a);
  }
  for (auto& [tag, attrs] :
       elements(text, {"include", "compiler", "mesh", "hfield", "texture", "skin"})) {
    if (tag != "include") {
      elements_.push_back(SceneElement{file, tag, attrs});
      continue;
    }
    const std::string path = resolveInclude(attribute(attrs, "file"));
    requireFile(file, "include", path);
    collect(path, depth + 1);
  }
}

void SceneFileScan::check() {
  // A compiler's folders apply to every asset of the scene, wherever it stands: MuJoCo loads
  // the assets after the whole file is read.
  for (const SceneElement& e : elements_) {
    if (e.tag != "compiler") continue;
    const std::string assets = attribute(e.attrs, "assetdir");
    const std::string mesh = attribute(e.attrs, "meshdir"), tex = attribute(e.attrs, "texturedir");
    meshdir_ = !mesh.empty() ? mesh : !assets.empty() ? assets : meshdir_;
    texturedir_ = !tex.empty() ? tex : !assets.empty() ? assets : texturedir_;
  }
  for (const SceneElement& e : elements_) {
    if (e.tag == "compiler") continue;
    if (e.tag == "mesh") {
      addMesh(e.file, e.attrs);
      continue;
    }
    for (const char* key :
         {"file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"}) {
      const std::string name = attribute(e.attrs, key);
      if (!name.empty())
        requireFile(e.file, e.tag + " " + name,
                    resolve(e.tag == "texture" ? texturedir_ : meshdir_, name));
    }
  }
}

}  // namespace

void checkSceneFiles(const std::string& path) {
  const std::string why = inputFileProblem(path);
  if (!why.empty()) throw InputError(path, "", "scene file " + why);
  SceneFileScan scan(path);
  scan.collect(path, 0);
  scan.check();
}

void checkCompiledScene(const mjModel* m, const std::string& path) {
  const double step = m->opt.timestep;
  if (!(step >= kMinTimestep && step <= kMaxTimestep)) {
    std::ostringstream s;
    s << "is " << step << " s; it must be in [" << kMinTimestep << ", " << kMaxTimestep
      << "] s (finer steps make a run take hours; longer ones make the servos and grasps "
         "unstable)";
    throw InputError(path, "option.timestep", s.str());
  }
}

}  // namespace nr
