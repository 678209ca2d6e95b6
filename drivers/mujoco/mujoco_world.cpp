// SPDX-License-Identifier: MIT
// Loads the generated model into MuJoCo and steps it on the virtual clock.
#include "drivers/mujoco/mujoco_world.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include <mujoco/mujoco.h>

#include "drivers/pose_eigen.h"

namespace rkg::drivers::mujoco {

namespace {

mjModel* loadFromString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "rkg_workcell.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0)
    throw DriverError(Fault::Communication, "MuJoCo: cannot make the model file in memory");
  const int i = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr)
    throw DriverError(Fault::Communication, std::string("MuJoCo rejected the model: ") + error);
  return m;
}

}  // namespace

MujocoWorld::MujocoWorld(const std::string& sceneJson, const WorldOptions& options)
    : clock_(options.timestep), scene_(sim::Scene::fromJson(sceneJson)) {
  if (options.seed != 0) scene_.randomize(options.seed);
  CameraOptions cam = options.camera;
  if (options.seed != 0) cam.seed = options.seed;
  ModelOptions mo;
  mo.timestep = options.timestep;
  mo.cameraMount = cam.mount;
  mo.cameraFovyDeg = cam.renderFovyDeg();
  mo.renderWidth = cam.renderWidth();
  mo.renderHeight = cam.renderHeight();
  mo.shadowSize = cam.shadows ? cam.shadowSize : 0;
  mo.seed = options.seed;
  mjcf_ = buildMjcf(sceneJson, scene_, mo, options.gripper, options.armModel);
  model_ = loadFromString(mjcf_);
  data_ = mj_makeData(model_);
  for (const sim::SceneObject& o : scene_.objects) {
    const int body = mj_name2id(model_, mjOBJ_BODY, ModelNames::object(o.name).c_str());
    objectBodies_.push_back(body);
    const int joint = mj_name2id(model_, mjOBJ_JOINT, ModelNames::slide(o.name).c_str());
    slideQpos_.push_back(joint >= 0 ? model_->jnt_qposadr[joint] : -1);
  }
  arm_ = std::make_unique<MujocoArm>(*this, clock_, options.arm);
  sim::Gen3Kinematics::Vector7 q = sim::Gen3Kinematics::homeJoints();
  if (scene_.start.joints) q = *scene_.start.joints;
  if (scene_.start.toolPose) {
    const auto solved = arm_->kinematics().inverse(*scene_.start.toolPose, q);
    if (!solved)
      throw sim::SceneError(scene_.name + ": the robot's start tool pose is unreachable");
    q = *solved;
  }
  arm_->resetJoints(q);
  stepperId_ = clock_.addStepper([this](double dt) { step(dt); });
  // Let the objects come to rest on what they stand on before anyone looks.
  const long settle = static_cast<long>(options.settleSeconds / options.timestep);
  // Quasi-static: free objects lose their speed every step, so objects that a scene file
  // places slightly into each other are pushed apart instead of thrown.
  std::vector<int> freeDofs;
  for (int j = 0; j < model_->njnt; ++j)
    if (model_->jnt_type[j] == mjJNT_FREE)
      for (int k = 0; k < 6; ++k) freeDofs.push_back(model_->jnt_dofadr[j] + k);
  for (long i = 0; i < settle; ++i) {
    step(options.timestep);
    for (int dof : freeDofs) data_->qvel[dof] = 0;
  }
  if (options.cameraEnabled) {
    camera_ = std::make_unique<MujocoCamera>(*this, clock_, cam);
    camera_->record();
  }
}

std::unique_ptr<MujocoWorld> MujocoWorld::fromFile(const std::string& path,
                                                   const WorldOptions& options) {
  std::ifstream in(path);
  if (!in) throw sim::SceneError("cannot open scene file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return std::make_unique<MujocoWorld>(ss.str(), options);
  } catch (const sim::SceneError& e) {
    throw sim::SceneError(path + ": " + e.what());
  }
}

MujocoWorld::~MujocoWorld() {
  clock_.removeStepper(stepperId_);
  camera_.reset();
  arm_.reset();
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void MujocoWorld::step(double dt) {
  const std::lock_guard lock(physics_);
  mj_step1(model_, data_);
  arm_->control(dt);
  mj_step2(model_, data_);
  arm_->check();
  arm_->publish();
  if (camera_) camera_->record();
}

MujocoCamera& MujocoWorld::camera() {
  if (!camera_) throw DriverError(Fault::Communication, "this MuJoCo world has no camera");
  return *camera_;
}

Eigen::Isometry3d MujocoWorld::objectPose(const std::string& name) const {
  const std::lock_guard lock(physics_);
  return objectPoseLocked(name);
}

Eigen::Isometry3d MujocoWorld::objectPoseLocked(const std::string& name) const {
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    if (scene_.objects[i].name != name) continue;
    const int b = objectBodies_[i];
    // xpos/xquat lag the state by one step after mj_step; read qpos-derived poses directly.
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    const int j = model_->body_jntadr[b];
    if (j >= 0 && model_->jnt_type[j] == mjJNT_FREE) {
      const double* q = data_->qpos + model_->jnt_qposadr[j];
      t.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
      t.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
      return t;
    }
    const double* p = data_->xpos + 3 * b;
    const double* r = data_->xquat + 4 * b;
    t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    t.linear() = Eigen::Quaterniond(r[0], r[1], r[2], r[3]).normalized().toRotationMatrix();
    return t;
  }
  throw sim::SceneError("no object " + name + " in the scene");
}

std::string MujocoWorld::objectOfBody(int body) const {
  // Parts hang directly off their object's body.
  for (std::size_t i = 0; i < objectBodies_.size(); ++i)
    if (objectBodies_[i] == body) return scene_.objects[i].name;
  return {};
}

sim::Scene& MujocoWorld::scene() {
  const std::lock_guard lock(physics_);
  updateSceneLocked();
  return scene_;
}

bool MujocoWorld::isInside(const std::string& object, const std::string& container) {
  const std::lock_guard lock(physics_);
  updateSceneLocked();
  return scene_.isInside(object, container);
}

std::string MujocoWorld::containerOf(const std::string& object) {
  const std::lock_guard lock(physics_);
  updateSceneLocked();
  return scene_.containerOf(object);
}

void MujocoWorld::updateSceneLocked() {
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    sim::SceneObject& o = scene_.objects[i];
    if (o.fixed) continue;
    if (o.joint && slideQpos_[i] >= 0) {
      o.joint->position = data_->qpos[slideQpos_[i]];
      o.pose = o.joint->closedPose;
      o.pose.translation() += o.joint->axis * o.joint->position;
    } else {
      o.pose = objectPoseLocked(o.name);
    }
    // Containment is read from the poses (isInside), not from the kinematic bookkeeping.
    o.restingIn.clear();
  }
}

}  // namespace rkg::drivers::mujoco
