#include "sim/sim_model.h"

#include <cstdlib>
#include <filesystem>

#include "core/hash.h"
#include "core/io.h"
#include "sim/mjcf_builder.h"

namespace semsafe::sim {
namespace fs = std::filesystem;
namespace {

mjModel* compile(const std::string& path) {
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) {
    std::string msg(error);
    for (auto& c : msg)
      if (c == '\n') c = ' ';
    throw SceneError(path + ": MuJoCo cannot load the model (" + msg + ")");
  }
  return m;
}

// A temporary directory removed on scope exit, so a failed build leaves nothing behind.
struct TempDir {
  std::string path;
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "semsafe-mjcf-XXXXXX").string();
    if (!mkdtemp(templ.data())) throw SceneError("cannot create a temporary directory for the MJCF");
    path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

std::unique_ptr<SimModel> SimModel::build(const SceneDescription& scene, const HeldObject& held,
                                          const BuildOptions& options) {
  std::string robot;
  try {
    robot = core::read_text_file(models_dir() + "/fr3.xml");
  } catch (const core::IoError& e) {
    throw SceneError(e.what());
  }
  const std::string held_xml = held_object_mjcf(held);
  const std::string scene_xml = scene_mjcf(scene, {options.offscreen_width, options.offscreen_height});
  TempDir dir;
  core::write_file_atomic(dir.path + "/fr3.xml", robot);
  core::write_file_atomic(dir.path + "/held_object.xml", held_xml);
  core::write_file_atomic(dir.path + "/scene.xml", scene_xml);
  mjModel* m = compile(dir.path + "/scene.xml");
  const std::string identity = "fr3.xml@" + core::hex64(core::fnv1a64(robot)) + " scene=" + scene.name +
                               " seed=" + std::to_string(scene.seed) + " held=" + held.name + " mjcf@" +
                               core::hex64(core::fnv1a64(held_xml, core::fnv1a64(scene_xml)));
  std::unique_ptr<SimModel> sim(new SimModel(m, identity));
  sim->index(&scene);
  return sim;
}

std::unique_ptr<SimModel> SimModel::load_file(const std::string& path) {
  if (!fs::exists(path)) throw SceneError(path + ": no such model file");
  std::string text;
  try {
    text = core::read_text_file(path);
  } catch (const core::IoError& e) {
    throw SceneError(e.what());
  }
  std::unique_ptr<SimModel> sim(new SimModel(compile(path), fs::path(path).filename().string() + "@" +
                                                                 core::hex64(core::fnv1a64(text))));
  sim->index(nullptr);
  return sim;
}

SimModel::SimModel(mjModel* m, std::string identity) : model_(m), identity_(std::move(identity)) {}

SimModel::~SimModel() { mj_deleteModel(model_); }

void SimModel::index(const SceneDescription* scene) {
  const mjModel* m = model_;
  tcp_site_ = mj_name2id(m, mjOBJ_SITE, "tcp");
  if (tcp_site_ < 0) throw SceneError("model has no site 'tcp'");
  for (int j = 0; j < 7; ++j) {
    const std::string name = "joint" + std::to_string(j + 1);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) throw SceneError("model has no joint '" + name + "'");
    arm_qpos_[j] = m->jnt_qposadr[id];
    arm_dof_[j] = m->jnt_dofadr[id];
  }
  // Robot bodies are link0 and everything below it; scene objects are bodies named obj_<name>.
  const int link0 = mj_name2id(m, mjOBJ_BODY, "link0");
  std::vector<int> body_instance(m->nbody, 0);
  for (int b = 1; b < m->nbody; ++b) {
    int root = b;
    while (m->body_parentid[root] != 0) root = m->body_parentid[root];
    if (root == link0) body_instance[b] = kRobotInstance;
  }
  if (scene) {
    for (const auto& obj : scene->objects) {
      const int b = mj_name2id(m, mjOBJ_BODY, object_body_name(obj.name).c_str());
      if (b >= 0) body_instance[b] = obj.instance_id;
    }
  }
  geom_instance_.assign(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) geom_instance_[g] = body_instance[m->geom_bodyid[g]];
}

int SimModel::keyframe(const std::string& name) const { return mj_name2id(model_, mjOBJ_KEY, name.c_str()); }

}  // namespace semsafe::sim
