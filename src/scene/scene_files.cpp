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

MeshCount objCount(const std::string& bytes) {
  MeshCount c;
  std::istringstream in(bytes);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) ++c.vertices;
    // A polygon of k corners is k - 2 triangles.
    if (line.rfind("f ", 0) == 0) c.faces += std::max(1L, countNumbers(line.substr(2)) - 2);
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

class SceneFileScan {
 public:
  explicit SceneFileScan(const std::string& main)
      : main_(main), dir_(fs::path(main).parent_path()) {}
  void scan(const std::string& file, int depth);

 private:
  std::string resolve(const std::string& dir_attr, const std::string& file) const {
    fs::path p(file);
    if (p.is_absolute()) return p.string();
    const fs::path d(dir_attr);
    return ((d.is_absolute() ? d : dir_ / d) / p).lexically_normal().string();
  }
  void requireFile(const std::string& in, const std::string& element, const std::string& path);
  void addMesh(const std::string& in, const std::string& attrs);
  void checkTotals(const std::string& in, const std::string& element) const;
  std::string main_;
  fs::path dir_;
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

void SceneFileScan::scan(const std::string& file, int depth) {
  if (depth > kMaxIncludeDepth)
    throw InputError(file, "include",
                     "includes nest deeper than " + std::to_string(kMaxIncludeDepth));
  std::string text = readInputFile(file);
  // Comments hold no elements.
  for (size_t a = text.find("<!--"); a != std::string::npos; a = text.find("<!--", a)) {
    const size_t b = text.find("-->", a);
    text.erase(a, b == std::string::npos ? std::string::npos : b + 3 - a);
  }
  for (const auto& [tag, attrs] :
       elements(text, {"include", "compiler", "mesh", "hfield", "texture", "skin"})) {
    if (tag == "compiler") {
      const std::string assets = attribute(attrs, "assetdir");
      const std::string mesh = attribute(attrs, "meshdir"), tex = attribute(attrs, "texturedir");
      meshdir_ = !mesh.empty() ? mesh : !assets.empty() ? assets : meshdir_;
      texturedir_ = !tex.empty() ? tex : !assets.empty() ? assets : texturedir_;
    } else if (tag == "include") {
      const std::string path = resolve("", attribute(attrs, "file"));
      requireFile(file, "include", path);
      scan(path, depth + 1);
    } else if (tag == "mesh") {
      addMesh(file, attrs);
    } else {
      for (const char* key :
           {"file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"}) {
        const std::string name = attribute(attrs, key);
        if (!name.empty())
          requireFile(file, tag + " " + name,
                      resolve(tag == "texture" ? texturedir_ : meshdir_, name));
      }
    }
  }
}

}  // namespace

void checkSceneFiles(const std::string& path) {
  const std::string why = inputFileProblem(path);
  if (!why.empty()) throw InputError(path, "", "scene file " + why);
  SceneFileScan(path).scan(path, 0);
}

void checkCompiledScene(const mjModel* m, const std::string& path) {
  const double step = m->opt.timestep;
  if (!(step > 0 && step <= kMaxTimestep)) {
    std::ostringstream s;
    s << "is " << step << " s; it must be in (0, " << kMaxTimestep
      << "] s (at 0 simulated time never advances; longer steps make the servos and grasps "
         "unstable)";
    throw InputError(path, "option.timestep", s.str());
  }
}

}  // namespace nr
