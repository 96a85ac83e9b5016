#include "wbc/model/model.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

namespace wbc {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Spatial cross products, [angular; linear] ordering.
Vector6d cross_motion(const Vector6d& v, const Vector6d& u) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(u.head<3>());
  r.tail<3>() = v.head<3>().cross(u.tail<3>()) + v.tail<3>().cross(u.head<3>());
  return r;
}
Vector6d cross_force(const Vector6d& v, const Vector6d& f) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  r.tail<3>() = v.head<3>().cross(f.tail<3>());
  return r;
}

// Spatial inertia about point o (world orientation) of mass m at c with rotational inertia Iw.
Matrix6d spatial_inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Iw,
                         const Eigen::Vector3d& o) {
  Matrix6d I;
  const Eigen::Matrix3d r = skew(c - o);
  I.topLeftCorner<3, 3>() = Iw - m * r * r;
  I.topRightCorner<3, 3>() = m * r;
  I.bottomLeftCorner<3, 3>() = -m * r;
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

}  // namespace

FrameRef Model::frame(const std::string& name) const {
  for (const auto& s : description.sites)
    if (s.name == name) return {s.body, s.pos, s.quat.toRotationMatrix()};
  int b = description.body_id(name);
  if (b >= 0) return {b, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
  throw std::out_of_range("robot has no site or body named '" + name + "'");
}

Model build_model(const RobotDescription& desc) {
  Model m;
  m.description = desc;
  m.nbody = static_cast<int>(desc.bodies.size());
  m.nq = desc.nq;
  m.nv = desc.nv;
  m.gravity = desc.gravity;
  m.total_mass = desc.total_mass;
  m.armature = Eigen::VectorXd::Zero(m.nv);
  m.dof_body.assign(m.nv, -1);
  m.dof_parent.assign(m.nv, -1);
  for (int b = 0; b < m.nbody; ++b) {
    const BodyDesc& bd = desc.bodies[b];
    m.parent.push_back(bd.parent);
    m.joint.push_back(bd.joint);
    m.pos.push_back(bd.pos);
    m.rot.push_back(bd.quat.normalized().toRotationMatrix());
    m.mass.push_back(bd.mass);
    m.com.push_back(bd.com);
    m.inertia.push_back(bd.inertia);
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), anchor = Eigen::Vector3d::Zero();
    double qpos0 = 0;
    int qadr = -1, vadr = -1, ndof = 0;
    if (bd.joint == JointKind::Hinge) {
      const JointDesc& j = desc.joints[bd.joint_index];
      axis = j.axis.normalized();
      anchor = j.anchor;
      qpos0 = j.qpos0;
      qadr = j.qadr;
      vadr = j.vadr;
      ndof = 1;
      m.armature[vadr] = j.armature;
    } else if (bd.joint == JointKind::Free) {
      qadr = 0;
      vadr = 0;
      ndof = 6;
    }
    m.axis.push_back(axis);
    m.anchor.push_back(anchor);
    m.qpos0.push_back(qpos0);
    m.qadr.push_back(qadr);
    m.vadr.push_back(vadr);
    int prev = b > 0 ? m.last_dof[bd.parent] : -1;
    for (int k = 0; k < ndof; ++k) {
      m.dof_body[vadr + k] = b;
      m.dof_parent[vadr + k] = prev;
      prev = vadr + k;
    }
    m.last_dof.push_back(prev);
  }
  return m;
}

Data::Data(const Model& m)
    : R(m.nbody, Eigen::Matrix3d::Identity()),
      x(m.nbody, Eigen::Vector3d::Zero()),
      xcom(m.nbody, Eigen::Vector3d::Zero()),
      S(Matrix6Xd::Zero(6, m.nv)),
      Sdot_v(Matrix6Xd::Zero(6, m.nv)),
      vel(m.nbody, Vector6d::Zero()),
      acc(m.nbody, Vector6d::Zero()),
      I(m.nbody, Matrix6d::Zero()),
      Ic(m.nbody, Matrix6d::Zero()),
      f(m.nbody, Vector6d::Zero()),
      M(Eigen::MatrixXd::Zero(m.nv, m.nv)),
      bias(Eigen::VectorXd::Zero(m.nv)),
      Ag(Matrix6Xd::Zero(6, m.nv)),
      v(Eigen::VectorXd::Zero(m.nv)) {}

void forward_kinematics(const Model& m, Data& d, const Eigen::Ref<const Eigen::VectorXd>& q) {
  double msum = 0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (int b = 1; b < m.nbody; ++b) {
    const int p = m.parent[b];
    switch (m.joint[b]) {
      case JointKind::Free: {
        d.x[b] = q.segment<3>(m.qadr[b]);
        Eigen::Quaterniond quat(q[m.qadr[b] + 3], q[m.qadr[b] + 4], q[m.qadr[b] + 5], q[m.qadr[b] + 6]);
        d.R[b] = quat.normalized().toRotationMatrix();
        break;
      }
      case JointKind::Hinge: {
        const Eigen::Matrix3d Rb = d.R[p] * m.rot[b];
        const Eigen::Vector3d xb = d.x[p] + d.R[p] * m.pos[b];
        const Eigen::Vector3d anchor_w = xb + Rb * m.anchor[b];
        d.R[b] = Rb * Eigen::AngleAxisd(q[m.qadr[b]] - m.qpos0[b], m.axis[b]).toRotationMatrix();
        d.x[b] = anchor_w - d.R[b] * m.anchor[b];
        break;
      }
      case JointKind::Fixed:
        d.R[b] = d.R[p] * m.rot[b];
        d.x[b] = d.x[p] + d.R[p] * m.pos[b];
        break;
    }
    d.xcom[b] = d.x[b] + d.R[b] * m.com[b];
    msum += m.mass[b];
    mc += m.mass[b] * d.xcom[b];
  }
  d.com = msum > 0 ? Eigen::Vector3d(mc / msum) : Eigen::Vector3d::Zero();
}

void forward_velocities(const Model& m, Data& d, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  forward_kinematics(m, d, q);
  d.v = v;
  const Eigen::Vector3d& o = d.com;
  // Motion subspaces (about the CoM) and body velocities, root to leaves.
  for (int b = 1; b < m.nbody; ++b) {
    const int p = m.parent[b];
    Vector6d vb = d.vel[p];
    const int a = m.vadr[b];
    if (m.joint[b] == JointKind::Hinge) {
      const Eigen::Vector3d u = d.R[b] * m.axis[b];
      const Eigen::Vector3d c = d.x[b] + d.R[b] * m.anchor[b];
      d.S.col(a) << u, (c - o).cross(u);
      vb += d.S.col(a) * v[a];
    } else if (m.joint[b] == JointKind::Free) {
      for (int k = 0; k < 3; ++k) {
        d.S.col(a + k).setZero();
        d.S(3 + k, a + k) = 1.0;
        const Eigen::Vector3d s = d.R[b].col(k);
        d.S.col(a + 3 + k) << s, (d.x[b] - o).cross(s);
      }
      vb += d.S.middleCols<6>(a) * v.segment<6>(a);
    }
    d.vel[b] = vb;
  }
}

void compute_all(const Model& m, Data& d, const Eigen::Ref<const Eigen::VectorXd>& q,
                 const Eigen::Ref<const Eigen::VectorXd>& v) {
  forward_velocities(m, d, q, v);
  const Eigen::Vector3d& o = d.com;
  // Forward pass: velocity-product accelerations, inertias, net forces at v̇ = 0.
  for (int b = 1; b < m.nbody; ++b) {
    const int p = m.parent[b];
    const Vector6d& vb = d.vel[b];
    Vector6d ab = d.acc[p];
    const int a = m.vadr[b];
    if (m.joint[b] == JointKind::Hinge) {
      d.Sdot_v.col(a) = cross_motion(d.vel[p], d.S.col(a)) * v[a];
      ab += d.Sdot_v.col(a);
    } else if (m.joint[b] == JointKind::Free) {
      // Translational axes are fixed in the world; rotational ones turn with the base itself.
      for (int k = 0; k < 3; ++k) {
        d.Sdot_v.col(a + k).setZero();
        d.Sdot_v.col(a + 3 + k) = cross_motion(vb, d.S.col(a + 3 + k)) * v[a + 3 + k];
        ab += d.Sdot_v.col(a + 3 + k);
      }
    }
    d.acc[b] = ab;
    d.I[b] = spatial_inertia(m.mass[b], d.xcom[b], d.R[b] * m.inertia[b] * d.R[b].transpose(), o);
    d.Ic[b] = d.I[b];
    // Net force of body b at zero joint acceleration and no gravity.
    const Vector6d h = d.I[b] * vb;
    d.f[b] = d.I[b] * ab + cross_force(vb, h);
  }
  // Backward pass: composite inertias and subtree forces.
  Vector6d agdot = Vector6d::Zero();
  for (int b = m.nbody - 1; b >= 1; --b) {
    const int p = m.parent[b];
    if (p > 0) {
      d.Ic[p] += d.Ic[b];
      d.f[p] += d.f[b];
    } else {
      agdot += d.f[b];  // a whole tree: ḣ at v̇ = 0 is the sum of its bodies' net forces
    }
  }
  Vector6d a_gravity;
  a_gravity << 0, 0, 0, -m.gravity;
  // M (CRBA), bias (RNEA) and A_G, column by column.
  d.M.setZero();
  Vector6d hg = Vector6d::Zero();
  for (int k = 0; k < m.nv; ++k) {
    const int b = m.dof_body[k];
    const Vector6d F = d.Ic[b] * d.S.col(k);
    for (int l = k; l >= 0; l = m.dof_parent[l]) {
      const double mkl = d.S.col(l).dot(F);
      d.M(k, l) = mkl;
      d.M(l, k) = mkl;
    }
    d.M(k, k) += m.armature[k];
    d.bias[k] = d.S.col(k).dot(d.f[b] + d.Ic[b] * a_gravity);
    d.Ag.col(k) << F.tail<3>(), F.head<3>();
    hg += F * v[k];
  }
  d.hg << hg.tail<3>(), hg.head<3>();
  d.Agdot_v << agdot.tail<3>(), agdot.head<3>();
}

Eigen::Vector3d frame_position(const Model&, const Data& d, const FrameRef& f) {
  return d.x[f.body] + d.R[f.body] * f.pos;
}

Eigen::Matrix3d frame_rotation(const Model&, const Data& d, const FrameRef& f) {
  return d.R[f.body] * f.rot;
}

Vector6d frame_velocity(const Model& m, const Data& d, const FrameRef& f) {
  const Eigen::Vector3d r = frame_position(m, d, f) - d.com;
  const Vector6d& s = d.vel[f.body];
  Vector6d out;
  out << s.tail<3>() + s.head<3>().cross(r), s.head<3>();
  return out;
}

void frame_jacobian(const Model& m, const Data& d, const FrameRef& f, Eigen::Ref<Matrix6Xd> J) {
  J.setZero();
  const Eigen::Vector3d r = frame_position(m, d, f) - d.com;
  for (int k = m.last_dof[f.body]; k >= 0; k = m.dof_parent[k]) {
    const auto s = d.S.col(k);
    J.block<3, 1>(0, k) = s.tail<3>() + s.head<3>().cross(r);
    J.block<3, 1>(3, k) = s.head<3>();
  }
}

Vector6d frame_jdot_v(const Model& m, const Data& d, const FrameRef& f) {
  const Eigen::Vector3d r = frame_position(m, d, f) - d.com;
  const Vector6d& a = d.acc[f.body];
  const Vector6d& s = d.vel[f.body];
  const Eigen::Vector3d w = s.head<3>();
  const Eigen::Vector3d vp = s.tail<3>() + w.cross(r);
  Vector6d out;
  out << a.tail<3>() + a.head<3>().cross(r) + w.cross(vp), a.head<3>();
  return out;
}

void com_jacobian(const Model& m, const Data& d, Eigen::Ref<Matrix3Xd> J) {
  J = d.Ag.topRows<3>() / m.total_mass;
}
Eigen::Vector3d com_jdot_v(const Model& m, const Data& d) {
  return d.Agdot_v.head<3>() / m.total_mass;
}
Eigen::Vector3d com_velocity(const Model& m, const Data& d) { return d.hg.head<3>() / m.total_mass; }

}  // namespace wbc
