#include "bullet_backend.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "contact_spring.hpp"
#include "wbc/error.hpp"

namespace wbc {

namespace {

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btQuaternion bt(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }
Eigen::Quaterniond eig(const btQuaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

constexpr int kRobotGroup = 2, kWorldGroup = 1;

}  // namespace

struct BulletBackend::World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> limits;
  std::unique_ptr<btMultiBody> body;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;

  ~World() {
    for (auto& l : limits) world.removeMultiBodyConstraint(l.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    for (auto& s : statics) world.removeCollisionObject(s.get());
    if (body) world.removeMultiBody(body.get());
  }
};

BulletBackend::BulletBackend() = default;
BulletBackend::~BulletBackend() = default;

void BulletBackend::load(const RobotDescription& r, const Scene& scene, const SimSettings& s) {
  dt_ = s.timestep;
  w_ = std::make_unique<World>();
  btMultiBodyDynamicsWorld& world = w_->world;
  world.setGravity(bt(r.gravity));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = 50;
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  const int nb = static_cast<int>(r.bodies.size());
  if (nb < 2 || r.bodies[1].joint != JointKind::Free || r.bodies[1].parent != 0)
    throw ConfigError("robot '" + r.file + "': Bullet needs body 1 to be the free-floating base");
  principal_.assign(nb, Eigen::Matrix3d::Identity());
  com_.assign(nb, Eigen::Vector3d::Zero());
  body_names_.resize(nb);
  std::vector<Eigen::Vector3d> diag(nb, Eigen::Vector3d::Zero());
  // Principal axes of each body's inertia (armature is not link inertia: see implicit_step()).
  std::vector<Eigen::Matrix3d> inertia(nb, Eigen::Matrix3d::Zero());
  for (int b = 1; b < nb; ++b) {
    inertia[b] = r.bodies[b].inertia;
    body_names_[b] = r.bodies[b].name;
    com_[b] = r.bodies[b].com;
  }
  for (int b = 1; b < nb; ++b) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia[b]);
    Eigen::Matrix3d R = es.eigenvectors();
    if (R.determinant() < 0) R.col(2) = -R.col(2);
    principal_[b] = R;
    diag[b] = es.eigenvalues().cwiseMax(1e-9);
    if (b > 1) {
      if (r.bodies[b].parent < 1) throw ConfigError("robot '" + r.file + "': body '" + r.bodies[b].name + "' is not under the base");
      if (r.bodies[b].joint == JointKind::Free)
        throw ConfigError("robot '" + r.file + "': Bullet backend supports one free joint (the base)");
    }
    if (r.bodies[b].mass <= 0) throw ConfigError("robot '" + r.file + "': body '" + r.bodies[b].name + "' has no mass");
  }

  w_->body = std::make_unique<btMultiBody>(nb - 2, r.bodies[1].mass, bt(diag[1]), false, false);
  mb_ = w_->body.get();
  for (int b = 2; b < nb; ++b) {
    const BodyDesc& bd = r.bodies[b];
    const int p = bd.parent;
    const Eigen::Matrix3d Qb = bd.quat.toRotationMatrix();
    // The link frame of b in the link frame of its parent at the reference configuration.
    const Eigen::Matrix3d Q = principal_[p].transpose() * Qb * principal_[b];
    const btQuaternion parent_to_this = bt(Eigen::Quaterniond(Q.transpose()));
    const int link = link_of(b), parent_link = link_of(p);
    if (bd.joint == JointKind::Hinge) {
      const JointDesc& j = r.joints[bd.joint_index];
      const Eigen::Vector3d pivot_parent = principal_[p].transpose() * (bd.pos + Qb * j.anchor - com_[p]);
      const Eigen::Vector3d pivot_to_com = principal_[b].transpose() * (com_[b] - j.anchor);
      const Eigen::Vector3d axis = principal_[b].transpose() * j.axis;
      mb_->setupRevolute(link, bd.mass, bt(diag[b]), parent_link, parent_to_this, bt(axis), bt(pivot_parent),
                         bt(pivot_to_com), true);
    } else {
      const Eigen::Vector3d pivot_parent = principal_[p].transpose() * (bd.pos - com_[p]);
      const Eigen::Vector3d pivot_to_com = principal_[b].transpose() * com_[b];
      mb_->setupFixed(link, bd.mass, bt(diag[b]), parent_link, parent_to_this, bt(pivot_parent), bt(pivot_to_com), true);
    }
  }
  mb_->finalizeMultiDof();
  const int ndof = 6 + mb_->getNumDofs();
  v0_.setZero(ndof);
  acc_.setZero(ndof);
  acc_imp_.setZero(ndof);
  dv_.setZero(ndof);
  unit_.setZero(ndof);
  minv_col_.setZero(ndof);
  A_.setIdentity(ndof, ndof);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(ndof);
  mb_->setLinearDamping(0);
  mb_->setAngularDamping(0);
  mb_->setMaxCoordinateVelocity(1e3);
  mb_->setMaxAppliedImpulse(1e6);
  mb_->setCanSleep(false);
  mb_->setHasSelfCollision(false);
  mb_->setUseGyroTerm(true);
  world.addMultiBody(mb_);

  nj_ = static_cast<int>(r.joints.size());
  joint_link_.resize(nj_);
  qpos0_.resize(nj_);
  damping_.resize(nj_);
  armature_.resize(nj_);
  qadr_.resize(nj_);
  vadr_.resize(nj_);
  for (int j = 0; j < nj_; ++j) {
    const JointDesc& jd = r.joints[j];
    joint_link_[j] = link_of(jd.body);
    qpos0_[j] = jd.qpos0;
    damping_[j] = jd.damping;
    armature_[j] = jd.armature;
    qadr_[j] = jd.qadr;
    vadr_[j] = jd.vadr;
    if (jd.lower < jd.upper) {
      w_->limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(mb_, joint_link_[j], jd.lower - jd.qpos0,
                                                                             jd.upper - jd.qpos0));
      world.addMultiBodyConstraint(w_->limits.back().get());
    }
  }

  // Colliders: each body's colliding geoms in one compound shape in its link frame.
  const ContactSpring spring = bullet_contact_spring(r);
  for (int b = 1; b < nb; ++b) {
    std::unique_ptr<btCompoundShape> compound;
    for (const GeomDesc& g : r.geoms) {
      if (g.body != b || !g.collides) continue;
      std::unique_ptr<btCollisionShape> shape;
      switch (g.type) {
        case GeomDesc::Type::Sphere: shape = std::make_unique<btSphereShape>(g.size[0]); break;
        case GeomDesc::Type::Capsule: shape = std::make_unique<btCapsuleShapeZ>(g.size[0], 2 * g.size[1]); break;
        case GeomDesc::Type::Cylinder:
          shape = std::make_unique<btCylinderShapeZ>(btVector3(g.size[0], g.size[0], g.size[1]));
          break;
        case GeomDesc::Type::Box: shape = std::make_unique<btBoxShape>(bt(g.size)); break;
        default:
          throw ConfigError("robot '" + r.file + "': geom '" + g.name + "' has a shape the Bullet backend cannot build");
      }
      shape->setMargin(0.0);
      if (!compound) compound = std::make_unique<btCompoundShape>();
      const Eigen::Vector3d p = principal_[b].transpose() * (g.pos - com_[b]);
      const Eigen::Quaterniond q(principal_[b].transpose() * g.quat.toRotationMatrix());
      compound->addChildShape(btTransform(bt(q), bt(p)), shape.get());
      w_->shapes.push_back(std::move(shape));
    }
    if (!compound) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb_, link_of(b));
    col->setCollisionShape(compound.get());
    col->setFriction(1.0);  // Bullet multiplies the two frictions: the world's is sim.friction
    col->setRestitution(0);
    // Friction anchors: a contact point within the friction cone keeps its place from one step to
    // the next, as static (Coulomb) friction does. Without them Bullet's velocity-level friction
    // lets a loaded stance foot creep (4 mm over a flat walk's step, 12 mm after a box landing,
    // where MuJoCo's foot stays within 2 mm).
    col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    // Compliant contact: the robot file's (contact_spring.hpp).
    col->setContactStiffnessAndDamping(spring.stiffness, spring.damping);
    world.addCollisionObject(col.get(), kRobotGroup, kWorldGroup);
    if (link_of(b) < 0) mb_->setBaseCollider(col.get());
    else mb_->getLink(link_of(b)).m_collider = col.get();
    w_->shapes.push_back(std::move(compound));
    w_->colliders.push_back(std::move(col));
  }

  // The world: ground plane and boxes, static.
  auto add_static = [&](std::unique_ptr<btCollisionShape> shape, const btTransform& t) {
    auto o = std::make_unique<btCollisionObject>();
    o->setCollisionShape(shape.get());
    o->setWorldTransform(t);
    o->setFriction(s.friction);
    o->setRestitution(0);
    world.addCollisionObject(o.get(), kWorldGroup, kRobotGroup);
    w_->shapes.push_back(std::move(shape));
    w_->statics.push_back(std::move(o));
  };
  btTransform ground_t;
  ground_t.setIdentity();
  add_static(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), scene.ground_z), ground_t);
  for (const SceneBox& box : scene.boxes) {
    const BoxSolid solid = box_solid(box, scene.ground_z);
    auto shape = std::make_unique<btBoxShape>(bt(solid.half_size));
    shape->setMargin(0.0);
    add_static(std::move(shape), btTransform(bt(Eigen::Quaterniond(solid.rotation)), bt(solid.centre)));
  }

  for (int k = 0; k < 2; ++k) {
    const FootDesc& f = r.feet[k];
    Foot& foot = feet_[k];
    foot.body = f.body;
    foot.link = link_of(f.body);
    foot.mass = r.bodies[f.body].mass;
    const SiteDesc& site = r.sites[f.ft_site];
    if (site.body != f.body) throw ConfigError("robot '" + r.file + "': F/T site '" + site.name + "' must be on the foot body");
    foot.site_pos = site.pos;
    foot.site_rot = site.quat.toRotationMatrix();
    foot.sole_pos = r.sites[f.sole_site].pos;
    foot.inertia = r.bodies[f.body].inertia;
  }
}

void BulletBackend::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  // Base: MuJoCo's free joint (origin position, orientation; origin velocity in the world,
  // angular velocity in the base frame) -> Bullet's base link (CoM, principal frame, world rates).
  const Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
  const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
  const Eigen::Vector3d c = q.head<3>() + R * com_[1];
  const Eigen::Vector3d w_world = R * v.segment<3>(3);
  mb_->setBasePos(bt(c));
  mb_->setWorldToBaseRot(bt(Eigen::Quaterniond(R * principal_[1]).conjugate()));
  mb_->setBaseVel(bt(v.head<3>() + w_world.cross(R * com_[1])));
  mb_->setBaseOmega(bt(w_world));
  for (int j = 0; j < nj_; ++j) {
    mb_->setJointPos(joint_link_[j], q[qadr_[j]] - qpos0_[j]);
    mb_->setJointVel(joint_link_[j], v[vadr_[j]]);
  }
  mb_->forwardKinematics(w_->scratch_q, w_->scratch_m);
  mb_->updateCollisionObjectWorldTransforms(w_->scratch_q, w_->scratch_m);
  time_ = 0;
  for (Foot& f : feet_) f.hist = 0;
  update_feet();
}

void BulletBackend::step(const double* tau, const Eigen::Vector3d& base_force) {
  const int n = 6 + mb_->getNumDofs();
  Eigen::Map<const Eigen::VectorXd> vel(mb_->getVelocityVector(), n);
  v0_ = vel;
  for (int j = 0; j < nj_; ++j)
    mb_->addJointTorque(joint_link_[j], tau[j] - damping_[j] * mb_->getJointVel(joint_link_[j]));
  mb_->addBaseForce(bt(base_force));
  w_->world.stepSimulation(dt_, 0, dt_);
  time_ += dt_;
  implicit_step();
  update_feet();
}

// MuJoCo's mass matrix has the joints' armature on its diagonal, M + A, and its Euler step
// integrates joint damping implicitly: q̈ = (M + A + h D)⁻¹ f, f the smooth and constraint forces
// with −D q̇ explicit. Bullet has neither: it stepped with M alone, q̈_b = M⁻¹ f. So
// q̈ = (I + M⁻¹ (A + h D))⁻¹ q̈_b, with M⁻¹ of the step's configuration from Bullet's
// articulated-body factorisation (one column per joint); velocities and positions are then
// re-integrated. Bullet's contact impulses were computed for M: under contact the corrected step
// leaves a small constraint drift that the next step's contact solve removes.
void BulletBackend::implicit_step() {
  const int n = 6 + mb_->getNumDofs();
  Eigen::Map<const Eigen::VectorXd> vel(mb_->getVelocityVector(), n);
  acc_ = (vel - v0_) / dt_;
  A_.setIdentity();
  for (int j = 0; j < nj_; ++j) {
    const double extra = armature_[j] + dt_ * damping_[j];
    if (extra <= 0) continue;
    const int dof = 6 + mb_->getLink(joint_link_[j]).m_dofOffset;
    unit_.setZero();
    unit_[dof] = 1.0;
    mb_->calcAccelerationDeltasMultiDof(unit_.data(), minv_col_.data(), w_->scratch_r, w_->scratch_v);
    A_.col(dof) += extra * minv_col_;
  }
  lu_.compute(A_);
  acc_imp_ = lu_.solve(acc_);  // into the sized member: no temporary
  dv_ = v0_ + dt_ * acc_imp_ - vel;  // new velocity minus Bullet's
  // Velocities, and positions by h·Δv (Bullet already moved them by h·v).
  mb_->setBaseOmega(mb_->getBaseOmega() + btVector3(dv_[0], dv_[1], dv_[2]));
  mb_->setBaseVel(mb_->getBaseVel() + btVector3(dv_[3], dv_[4], dv_[5]));
  mb_->setBasePos(mb_->getBasePos() + dt_ * btVector3(dv_[3], dv_[4], dv_[5]));
  const btVector3 dw = dt_ * btVector3(dv_[0], dv_[1], dv_[2]);
  if (dw.length() > 0) {
    const btQuaternion rot(dw.normalized(), dw.length());  // world frame
    mb_->setWorldToBaseRot((mb_->getWorldToBaseRot() * rot.inverse()).normalized());
  }
  for (int j = 0; j < nj_; ++j) {
    const int link = joint_link_[j], dof = 6 + mb_->getLink(link).m_dofOffset;
    mb_->setJointVel(link, mb_->getJointVel(link) + dv_[dof]);
    mb_->setJointPos(link, mb_->getJointPos(link) + dt_ * dv_[dof]);
  }
  mb_->forwardKinematics(w_->scratch_q, w_->scratch_m);
  mb_->updateCollisionObjectWorldTransforms(w_->scratch_q, w_->scratch_m);
}

// The foot's balance after the step: contact forces on it, its weight, m·a of its CoM.
void BulletBackend::update_feet() {
  btDispatcher* disp = w_->world.getDispatcher();
  const Eigen::Vector3d g = eig(w_->world.getGravity());
  for (int k = 0; k < 2; ++k) {
    Foot& f = feet_[k];
    const btTransform& lt = mb_->getLink(f.link).m_cachedWorldTransform;
    const Eigen::Matrix3d RL = Eigen::Quaterniond(eig(lt.getRotation())).toRotationMatrix();
    const Eigen::Vector3d cL = eig(lt.getOrigin());
    // Body frame: link frame rotated back by the principal axes, origin at −com.
    const Eigen::Matrix3d Rb = RL * principal_[f.body].transpose();
    const Eigen::Vector3d pb = cL - Rb * com_[f.body];
    const Eigen::Vector3d s = pb + Rb * f.site_pos;
    const Eigen::Matrix3d Rs = Rb * f.site_rot;
    const Eigen::Vector3d sole = pb + Rb * f.sole_pos;
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    Eigen::Vector3d torque_sole = Eigen::Vector3d::Zero();
    f.contact = false;
    const btCollisionObject* mine = mb_->getLink(f.link).m_collider;
    for (int m = 0; m < disp->getNumManifolds(); ++m) {
      const btPersistentManifold* man = disp->getManifoldByIndexInternal(m);
      const bool a = man->getBody0() == mine, b = man->getBody1() == mine;
      if (!a && !b) continue;
      for (int i = 0; i < man->getNumContacts(); ++i) {
        const btManifoldPoint& pt = man->getContactPoint(i);
        if (pt.getDistance() > 0 && pt.getAppliedImpulse() <= 0) continue;
        // The force on body A; body B gets the opposite.
        Eigen::Vector3d fi = (eig(pt.m_normalWorldOnB) * pt.getAppliedImpulse() +
                              eig(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                              eig(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2) / dt_;
        if (!a) fi = -fi;
        const Eigen::Vector3d at = eig(a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
        force += fi;
        torque += (at - s).cross(fi);
        torque_sole += (at - sole).cross(fi);
        if (pt.getDistance() <= 1e-4) f.contact = true;
      }
    }
    for (int i = 0; i < 3; ++i) {
      f.ground.force[i] = force[i];
      f.ground.torque[i] = torque_sole[i];
    }
    // m·a of the CoM by a second difference of its last three positions.
    f.com_hist[2] = f.com_hist[1];
    f.com_hist[1] = f.com_hist[0];
    f.com_hist[0] = cL;
    f.hist = std::min(f.hist + 1, 3);
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    if (f.hist == 3) acc = (f.com_hist[0] - 2 * f.com_hist[1] + f.com_hist[2]) / (dt_ * dt_);
    const Eigen::Vector3d body_force = f.mass * (g - acc);
    force += body_force;
    torque += (cL - s).cross(body_force);
    // The rate of the foot's angular momentum about its CoM: ω_n from R_n = exp(ω_n dt) R_n−1.
    Eigen::Vector3d omega = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
    if (f.hist >= 2) {
      const Eigen::AngleAxisd turn(Rb * f.last_rot.transpose());
      omega = turn.angle() * turn.axis() / dt_;
      if (f.hist == 3) alpha = (omega - f.last_omega) / dt_;
    }
    f.last_rot = Rb;
    f.last_omega = omega;
    const Eigen::Matrix3d Iw = Rb * f.inertia * Rb.transpose();
    torque -= Iw * alpha + omega.cross(Iw * omega);
    const Eigen::Vector3d fs = Rs.transpose() * force, ts = Rs.transpose() * torque;
    for (int i = 0; i < 3; ++i) {
      f.ft.force[i] = fs[i];
      f.ft.torque[i] = ts[i];
    }
  }
}

void BulletBackend::read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v, std::array<Wrench, 2>& ft,
                         std::array<bool, 2>& foot_contact) const {
  const Eigen::Matrix3d RL = eig(mb_->getWorldToBaseRot()).conjugate().toRotationMatrix();
  const Eigen::Matrix3d R = RL * principal_[1].transpose();
  const Eigen::Vector3d w_world = eig(mb_->getBaseOmega());
  const Eigen::Vector3d rc = R * com_[1];
  q.head<3>() = eig(mb_->getBasePos()) - rc;
  const Eigen::Quaterniond quat(R);
  q[3] = quat.w();
  q[4] = quat.x();
  q[5] = quat.y();
  q[6] = quat.z();
  v.head<3>() = eig(mb_->getBaseVel()) - w_world.cross(rc);
  v.segment<3>(3) = R.transpose() * w_world;
  for (int j = 0; j < nj_; ++j) {
    q[qadr_[j]] = mb_->getJointPos(joint_link_[j]) + qpos0_[j];
    v[vadr_[j]] = mb_->getJointVel(joint_link_[j]);
  }
  for (int k = 0; k < 2; ++k) {
    ft[k] = feet_[k].ft;
    foot_contact[k] = feet_[k].contact;
  }
}

void BulletBackend::read_ground_wrench(std::array<Wrench, 2>& w) const {
  for (int k = 0; k < 2; ++k) w[k] = feet_[k].ground;
}

const char* BulletBackend::body_in_contact() const {
  btDispatcher* disp = w_->world.getDispatcher();
  for (int m = 0; m < disp->getNumManifolds(); ++m) {
    const btPersistentManifold* man = disp->getManifoldByIndexInternal(m);
    for (const btCollisionObject* o : {man->getBody0(), man->getBody1()}) {
      const auto* col = btMultiBodyLinkCollider::upcast(o);
      if (!col || col->m_link == feet_[0].link || col->m_link == feet_[1].link) continue;
      for (int i = 0; i < man->getNumContacts(); ++i) {
        if (man->getContactPoint(i).getDistance() > 0) continue;
        return body_names_[body_of(col->m_link)].c_str();
      }
    }
  }
  return nullptr;
}

}  // namespace wbc

WBC_SIM_BACKEND("bullet", wbc::BulletBackend)
